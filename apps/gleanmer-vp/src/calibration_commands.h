#pragma once
// gleanmer-vp's `calibrate` and `validate` subcommands (docs/calibration.md): CLI11 options over
// gleanmer::calibration's runCalibrateCommand / runValidateCommand. Like `sweep`, they run from
// their callbacks during parse() and end it with CLI::Success or CLI::RuntimeError(code).
namespace CLI {
class App;
}

namespace gleanmer::vp {

void addCalibrateCommand(CLI::App& app);
void addValidateCommand(CLI::App& app);

}  // namespace gleanmer::vp
