#include "etde/dds/frame_input.h"

#include <dds/ddsi/ddsi_serdata.h>

namespace etde::dds {

FrameInput::FrameInput(Participant& participant)
    : frame_reader_(participant.CreateReader(Topic::kFrame)) {
  if (participant.transport().shared_memory) {
    shm_reader_ = participant.CreateReader(Topic::kFrameShm);
  }
}

FrameInput::~FrameInput() {
  Release();
  dds_sample_free(&frame_msg_, &etde_msg_PointCloudFrame_desc, DDS_FREE_CONTENTS);
}

void FrameInput::Release() {
  if (held_ != nullptr) ddsi_serdata_unref(held_);
  held_ = nullptr;
}

bool FrameInput::TakeShm(Sample& sample) {
  ddsi_serdata* sd = nullptr;
  if (Check(dds_takecdr(shm_reader_, &sd, 1, &sample.info, DDS_ANY_STATE),
            "taking a shared-memory frame") <= 0) {
    return false;
  }
  held_ = sd;
  sample.shared_memory = sd->iox_chunk != nullptr;
  if (!sample.info.valid_data) return true;
  if (sample.shared_memory) {
    // A fixed-size type's chunk always holds the raw sample: a loaned one as the camera wrote
    // it, a written one memcpy'd (Cyclone 0.10 dds_write.c, fill_iox_chunk).
    sample.view = ViewOf(*static_cast<const etde_msg_PointCloudFrameShm*>(sd->iox_chunk));
    return true;
  }
  if (!copy_) copy_ = std::make_unique<etde_msg_PointCloudFrameShm>();
  if (!ddsi_serdata_to_sample(sd, copy_.get(), nullptr, nullptr)) {
    throw DdsError("etde/frame/shm: a sample that does not deserialise");
  }
  sample.view = ViewOf(*copy_);
  return true;
}

bool FrameInput::Take(Sample& sample) {
  Release();
  if (shm_reader_ != 0 && TakeShm(sample)) return true;
  void* samples[1] = {&frame_msg_};
  if (Check(dds_take(frame_reader_, samples, &sample.info, 1, 1), "taking a frame") <= 0) {
    return false;
  }
  sample.shared_memory = false;
  if (sample.info.valid_data) sample.view = ViewOf(frame_msg_);
  return true;
}

}  // namespace etde::dds
