#pragma once
// Model descriptions the system and input-CSV entries bind against, parsed once from XML built
// here, so those targets need no FMU on disk. Their variable names are the ones our .ssd files
// and CSV inputs use, so seeds reach the binding code, plus inputs and parameters of every type.

#include <filesystem>
#include <memory>

#include "flm/master/model_description.hpp"

namespace flm::fuzz {

/// "reference" (flm_step-like), "plant" (flm_plant / foreign_integrator-like) or "controller"
/// (flm_lqr / foreign_gain-like, with inputs of every type).
std::shared_ptr<const master::model_description> builtin_model(const char* kind);

/// The model a component source names: "step"/"reference" → reference, "plant"/"integrator" →
/// plant, anything else → controller.
std::shared_ptr<const master::model_description> builtin_model_for(const std::filesystem::path& fmu);

} // namespace flm::fuzz
