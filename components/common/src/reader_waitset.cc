#include "etde/dds/reader_waitset.h"

#include "etde/dds/participant.h"

namespace etde::dds {

ReaderWaitSet::ReaderWaitSet(dds_entity_t participant, std::initializer_list<dds_entity_t> readers)
    : waitset_(Check(dds_create_waitset(participant), "creating a waitset")) {
  for (dds_entity_t reader : readers) {
    if (reader == 0) continue;  // a reader the component does not have (e.g. no shared memory)
    // A read condition triggers on data only (the reader itself would also trigger on the
    // deadline and liveliness statuses, which the health reporter polls).
    const dds_entity_t cond =
        Check(dds_create_readcondition(reader, DDS_ANY_STATE), "read condition");
    Check(dds_waitset_attach(waitset_, cond, reader), "attaching to the waitset");
  }
}

ReaderWaitSet::~ReaderWaitSet() {
  dds_delete(waitset_);
}

void ReaderWaitSet::Wait(dds_duration_t timeout_ns) {
  Check(dds_waitset_wait(waitset_, nullptr, 0, timeout_ns), "waiting for samples");
}

bool TakeNext(dds_entity_t reader, void* sample, dds_sample_info_t& info) {
  void* samples[1] = {sample};
  const dds_return_t n = Check(dds_take(reader, samples, &info, 1, 1), "taking a sample");
  return n > 0;
}

}  // namespace etde::dds
