#pragma once
// Runtime features turned into template arguments once, at the call of a pass: the pass is
// compiled for each combination, with no branch on a feature inside its loops (a dry scene
// compiles to passes without bridge code).
//
//   dispatch([&]<bool Wet, bool Gas>() { pass<Wet, Gas>(); }, wet, gas);
namespace wetbed {

template <bool... Chosen, class F>
inline void dispatch(F&& f) {
  f.template operator()<Chosen...>();
}

template <bool... Chosen, class F, class... Rest>
inline void dispatch(F&& f, bool first, Rest... rest) {
  if (first) dispatch<Chosen..., true>(f, rest...);
  else dispatch<Chosen..., false>(f, rest...);
}

}  // namespace wetbed
