#pragma once
// Progress reporting and cooperative cancellation for long engine computations.
#include <functional>
#include <stdexcept>
#include <string_view>

namespace scole {

// Called with a fraction in [0,1] and a short stage label. Returns false to ask
// the computation to stop; the engine then throws Cancelled at that point.
using ProgressFn = std::function<bool(double fraction, std::string_view stage)>;

struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("cancelled") {}
};

// Reports progress (if a callback is set) and throws Cancelled when asked to stop.
inline void report_progress(const ProgressFn& fn, double fraction, std::string_view stage) {
  if (fn && !fn(fraction, stage)) throw Cancelled();
}

}  // namespace scole
