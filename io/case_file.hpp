#pragma once
// Case files: TOML in, a validated Scene out (and the fully resolved case as TOML text,
// every default filled in, so that a run can be reproduced from its output alone).
//
// Every problem is reported before any work, naming the file, the key and the reason:
//   cases/x.toml: particles.diameter: must be > 0 m (got -0.0012)
// Unknown keys are refused (with a suggestion when a known key is one typo away).
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/scene.hpp"

namespace wetbed::io {

class CaseError : public std::runtime_error {
 public:
  explicit CaseError(const std::vector<std::string>& problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

struct ResolvedCase {
  Scene scene;
  std::string name;                   // the case file's stem, names the outputs
  std::string source;                 // the file it came from
  std::string resolved_toml;          // every key, defaults included
  std::vector<std::string> notes;     // how derived values were chosen (e.g. the time step)
  std::vector<std::string> warnings;  // accepted, but worth a word
};

// Read `path`, apply `overrides` ("key=value", value in TOML syntax; a bare word is
// taken as a string), validate, resolve. Throws CaseError listing every problem.
ResolvedCase load_case(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from TOML text (tests; `source` names it in messages).
ResolvedCase load_case_text(const std::string& text, const std::string& source,
                            const std::vector<std::string>& overrides = {});

// Whether `recorded`, a resolved case written by this or an earlier build (a run's
// .resolved.toml, a checkpoint's case), is the case `now`: the same text, or the same once
// this build resolves it again. A key added since then takes its default there, which
// keeps the earlier behaviour, so a new key alone does not make a stopped run start afresh.
bool same_resolved_case(const std::string& recorded, const ResolvedCase& now);

}  // namespace wetbed::io
