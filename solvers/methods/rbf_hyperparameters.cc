#include "solvers/methods/rbf_hyperparameters.h"

#include "solvers/selection/rkhs_penalty.h"

namespace nullspace::internal {

nlohmann::json RbfHyperparameters(const ProblemSpec& spec,
                                  const HyperparameterChoice& choice,
                                  const RbfCentres& centres, bool centres_auto,
                                  bool rkhs) {
  nlohmann::json hyper = choice.ToJson();
  hyper["centres"] = centres.centres.rows();
  hyper["centres_auto"] = centres_auto;
  hyper["centres_source"] = centres.source;
  hyper["penalty"] = PenaltyName(rkhs);
  hyper["loss"] = ToString(spec.solver.loss);
  hyper["loss_scale"] = spec.solver.loss_scale;
  hyper["seed"] = spec.seed;
  return hyper;
}

nlohmann::json RbfSettings::SettingsJson() const {
  return {{"centres", centres},
          {"width", width},
          {"regularization", regularization},
          {"length_scale", length_scale},
          {"centres_auto", centres_auto},
          {"width_auto", width_auto},
          {"regularization_auto", regularization_auto}};
}

}  // namespace nullspace::internal
