#pragma once
// Live frames out to VTuber apps over the VMC protocol (OSC over UDP, https://protocol.vmc.info): each frame is
// one OSC bundle of /VMC/Ext/Blend/Val (blend shape name, weight) for every vowel, then /VMC/Ext/Blend/Apply, so a
// receiver (VSeeFace, VNyan, Warudo, VMagicMirror, ...) moves the avatar's mouth to it at once. One bundle is one
// UDP datagram: a frame arrives whole or not at all, never half applied.
#include <string>
#include <string_view>
#include <vector>

#include "stream/streaming_lip_sync.h"

namespace vocalip {

// The receiver's address, from "HOST:PORT" ("127.0.0.1:39539", "[::1]:39539"). Throws Error, saying what to give.
struct VmcAddress {
  std::string host;
  std::string port;
};
VmcAddress parse_vmc_address(std::string_view host_port);

// The blend shape name of each target (in targets order) from --vmc-names: "vrm0" (VRM 0.x presets A I U E O,
// what VMC receivers use by default), "vrm1" (VRM 1.0 aa ih ou ee oh), or the rig's own names in target order,
// comma-separated ("MTH_A,MTH_I,MTH_U,MTH_E,MTH_O"). Throws Error for anything else.
std::vector<std::string> vmc_blend_names(std::string_view option, const std::vector<std::string>& targets);

class VmcSender {
 public:
  // Resolves the host now, so a wrong one is an error before any audio is read. Throws Error.
  VmcSender(const VmcAddress& address, std::vector<std::string> blend_names);
  ~VmcSender();
  VmcSender(const VmcSender&) = delete;
  VmcSender& operator=(const VmcSender&) = delete;

  // Sends the frame's bundle. Throws Error when it cannot be sent (no route, a message too long for UDP).
  void send(const StreamFrame& frame);

 private:
  void* address_ = nullptr;  // liblo's lo_address (an opaque pointer), kept out of this header
  std::vector<std::string> names_;
  std::string where_;  // "HOST:PORT", for messages
};

}  // namespace vocalip
