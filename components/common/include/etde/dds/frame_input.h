// The frames ETDE reads: etde/frame (PointCloudFrame, over the network or Cyclone's serialised
// shared-memory path) and, when the participant has shared memory, etde/frame/shm
// (PointCloudFrameShm, which the camera writes into a loaned iceoryx chunk). A shared-memory
// frame is read in place: dds_takecdr hands over the sample that owns the chunk, the view points
// into the chunk, and the chunk goes back to RouDi when the next frame is taken (or on Release).
// Both topics give the same FrameSampleView (convert.h), so one CheckFrame and one WireToFrame
// serve both.
#pragma once

#include <dds/dds.h>

#include <memory>
#include <vector>

#include "etde/dds/convert.h"
#include "etde/dds/participant.h"

struct ddsi_serdata;

namespace etde::dds {

class FrameInput {
 public:
  explicit FrameInput(Participant& participant);
  ~FrameInput();
  FrameInput(const FrameInput&) = delete;
  FrameInput& operator=(const FrameInput&) = delete;

  // etde/frame's reader, and etde/frame/shm's (0 without shared memory).
  dds_entity_t frame_reader() const { return frame_reader_; }
  dds_entity_t shm_reader() const { return shm_reader_; }

  struct Sample {
    FrameSampleView view;  // valid until the next Take or Release
    dds_sample_info_t info;
    bool shared_memory;  // read in place from an iceoryx chunk (etde/frame/shm)
  };
  // Returns the previous sample's loan, then takes the oldest frame of etde/frame/shm, else of
  // etde/frame. False when neither has one. `info.valid_data` false: an instance-state change.
  bool Take(Sample& sample);
  // Returns the held loan (the chunk goes back to RouDi's pool).
  void Release();

 private:
  bool TakeShm(Sample& sample);

  dds_entity_t frame_reader_ = 0;
  dds_entity_t shm_reader_ = 0;
  etde_msg_PointCloudFrame frame_msg_{};
  ddsi_serdata* held_ = nullptr;  // the etde/frame/shm sample whose chunk the view points into
  // An etde/frame/shm sample that came without a chunk (a writer not on shared memory):
  // deserialised here, allocated on the first such sample.
  std::unique_ptr<etde_msg_PointCloudFrameShm> copy_;
};

}  // namespace etde::dds
