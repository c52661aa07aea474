// SIGINT/SIGTERM request a clean shutdown: loops poll StopRequested() (their waits time out
// every few tens of milliseconds), delete their DDS entities and exit 0.
#pragma once

namespace etde::dds {

void InstallStopHandlers();
bool StopRequested();
void RequestStop();

}  // namespace etde::dds
