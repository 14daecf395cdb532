// Third-party libraries' own log lines, kept off stderr: urdfdom prints through console_bridge
// ("Error: ..." lines before ours). Whoever calls urdfdom runs it through this, and puts what it
// logged into its own one error message.
#pragma once

#include <functional>
#include <string>

namespace telegrasp {

/// Runs `body` with console_bridge's output captured instead of printed, one caller at a time (the
/// handler is process-global); returns the error-level messages joined by "; " (empty when none).
/// An exception from `body` propagates after the previous handler is restored.
std::string run_capturing_console_bridge(const std::function<void()>& body);

}  // namespace telegrasp
