// Waiting on several readers at once (a waitset of read conditions) and taking one sample at a
// time into a caller-owned, reused sample (Cyclone grows its sequences once, then reuses them).
#pragma once

#include <dds/dds.h>

#include <initializer_list>

namespace etde::dds {

class ReaderWaitSet {
 public:
  // A reader of 0 (one the component does not have) is left out.
  ReaderWaitSet(dds_entity_t participant, std::initializer_list<dds_entity_t> readers);
  ~ReaderWaitSet();
  ReaderWaitSet(const ReaderWaitSet&) = delete;
  ReaderWaitSet& operator=(const ReaderWaitSet&) = delete;
  // Returns when data is available on any reader or after `timeout_ns`.
  void Wait(dds_duration_t timeout_ns);

 private:
  dds_entity_t waitset_;
};

// Takes the oldest sample of `reader` into `*sample`. Returns false when there is none.
// `info.valid_data` is false for instance-state changes (dispose, no writers).
bool TakeNext(dds_entity_t reader, void* sample, dds_sample_info_t& info);

}  // namespace etde::dds
