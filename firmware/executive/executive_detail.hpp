#pragma once
// Internal to the executive's sources: the warning classes (one throttle
// slot each, Executive::kWarnClasses).
namespace bins::exec_detail {
enum WarnClass : int {
  kWarnSlip = 0,
  kWarnOverrun,
  kWarnReject,
  kWarnSequence,
  kWarnSilence,
  kWarnTx,
  kWarnInput,
  kWarnCommand,
  kWarnRestart,
  kNumWarnClasses
};
}  // namespace bins::exec_detail
