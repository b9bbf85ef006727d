#pragma once
// Model-file writer: the inverse of load_model_file. Serialises a rig and any RollModel family
// (polynomial, derivative, lag) to model-file TOML (docs/model-files.md) that parse_model reads back to
// the same model: every number is printed with %.17g, and angles (stored in rad, written in degrees)
// are written as the shortest decimal whose conversion back to rad gives the same double.
//
// The model's own coefficients are written (its default parameters): a ".scale" parameter is 1 by
// construction of the file format.

#include <string>

#include "wingrock/rom/rig_parameters.hpp"
#include "wingrock/rom/roll_model.hpp"

namespace wingrock::rom {

struct ModelFileWriteOptions {
  // Written at the top, each line prefixed by "# " (empty: no header comment).
  std::string header_comment;
  // Optional report of the fit that produced the model, appended verbatim after the model. It must be
  // TOML that defines only the top-level table `fit` (headers [fit], [fit.x], [[fit.x]]); the reader
  // keeps it uninterpreted in resolved_toml.
  std::string fit_toml;
};

// The model file text. Throws std::invalid_argument when the model cannot be expressed in the format:
// an unknown family, tabulated coefficients on different alpha grids or with different interpolation
// methods (the format has one [tables] grid), a fit_toml that is not valid TOML or defines anything
// besides `fit`, or an invalid rig (RigParameters::validate()). The text is parsed back before it is
// returned, so what this returns always loads.
std::string model_file_toml(const RigParameters& rig, const RollModel& model,
                            const ModelFileWriteOptions& options = {});

// The text of an angle in degrees for a model file: the shortest decimal d (%.{1..17}g) with
// d * (pi / 180) == radians exactly, else the nearest such double found next to radians * 180 / pi,
// else %.17g of radians * 180 / pi.
std::string degrees_text(double radians);

}  // namespace wingrock::rom
