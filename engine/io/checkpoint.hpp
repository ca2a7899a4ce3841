// Checkpoints of a dynamic run (docs/reliability.md, section 4.4): the state a run can continue
// from (RunState) with the identity of its model, as one JSON file written whole through
// WriteOutput (a temporary renamed into place: a kill never leaves a broken checkpoint), every
// number written so that it reads back as the same double (a resumed run of the built-in
// stepper is bitwise the uninterrupted one).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/dynamics/trajectory.hpp"
#include "engine/io/model_file.hpp"

namespace ancf {

// The identity of a model and its analysis: a 64-bit FNV-1a hash, in hex, of the model file as
// WriteModelFile writes it, leaving out what may change between a run and its continuation
// (the outputs and the run bounds max_seconds and max_steps).
std::string ModelHash(const ModelFile& file);

// Every integrator statistic as JSON: steps, residual_evaluations, jacobian_evaluations,
// newton_iterations, error_test_failures, convergence_failures, last_step [s], last_order.
nlohmann::json StatsJson(const IntegratorStats& stats);

struct Checkpoint {
  RunState state;
  nlohmann::json extra;  // what the executable adds (its running maxima, ...)
};

// Writes the checkpoint of model_hash's run to path as option names it; throws OutputError.
void WriteCheckpoint(const std::string& path, const std::string& option, const Checkpoint& checkpoint,
                     const std::string& model_hash);

// Reads a checkpoint; throws std::invalid_argument "<option> <path>: <reason>" when it cannot
// be read, is not a checkpoint, or belongs to another model or analysis (its hash differs).
Checkpoint ReadCheckpoint(const std::string& path, const std::string& option, const std::string& model_hash);

}  // namespace ancf
