#pragma once

#include "solver/ocp/reverse_ad.h"

namespace vertiplan::ocp {

// Optional reverse-mode entry points. A model, running cost or path
// constraint that also derives from the matching interface can be taped
// (Rev), and the NLP can then take each point's exact Hessian by
// forward-over-reverse on the tape (nlp::Settings::reverse_mode_hessian).
// Each must compute the same function as the object's double overload.
class ReverseDynamics {
 public:
  virtual ~ReverseDynamics() = default;
  virtual void EvaluateReverse(const RevVector& x, const RevVector& u,
                               const RevVector& p, RevVector& xdot) const = 0;
};

class ReverseRunningCost {
 public:
  virtual ~ReverseRunningCost() = default;
  virtual Rev EvaluateReverse(const RevVector& x, const RevVector& u,
                              const RevVector& p) const = 0;
};

class ReversePathConstraint {
 public:
  virtual ~ReversePathConstraint() = default;
  virtual void EvaluateReverse(const RevVector& x, const RevVector& u,
                               const RevVector& p, RevVector& g) const = 0;
};

}  // namespace vertiplan::ocp
