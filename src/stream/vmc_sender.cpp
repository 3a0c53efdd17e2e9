#include "stream/vmc_sender.h"

#include <lo/lo.h>
#include <netdb.h>
#include <sys/socket.h>

#include <map>

#include "core/error.h"

namespace vocalip {

VmcAddress parse_vmc_address(std::string_view host_port) {
  const std::string usage = "give --vmc HOST:PORT, e.g. --vmc 127.0.0.1:39539 (the receiving app's VMC port)";
  const size_t colon = host_port.rfind(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == host_port.size())
    throw Error("--vmc '" + std::string(host_port) + "' is not HOST:PORT; " + usage);
  std::string host(host_port.substr(0, colon)), port(host_port.substr(colon + 1));
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const bool digits = port.find_first_not_of("0123456789") == std::string::npos && port.size() <= 5;
  if (!digits || std::stoi(port) < 1 || std::stoi(port) > 65535)
    throw Error("--vmc port '" + port + "' is not a port number (1 to 65535); " + usage);
  return {host, port};
}

std::vector<std::string> vmc_blend_names(std::string_view option, const std::vector<std::string>& targets) {
  static const std::map<std::string, std::map<std::string, std::string>, std::less<>> presets = {
      {"vrm0", {{"a", "A"}, {"i", "I"}, {"u", "U"}, {"e", "E"}, {"o", "O"}}},
      {"vrm1", {{"a", "aa"}, {"i", "ih"}, {"u", "ou"}, {"e", "ee"}, {"o", "oh"}}}};
  std::vector<std::string> names;
  if (auto preset = presets.find(option); preset != presets.end()) {
    for (const std::string& target : targets) names.push_back(preset->second.at(target));
    return names;
  }
  size_t start = 0;
  for (size_t comma; (comma = option.find(',', start)) != std::string_view::npos; start = comma + 1)
    names.emplace_back(option.substr(start, comma - start));
  names.emplace_back(option.substr(start));
  bool empty = false;
  for (const std::string& name : names) empty = empty || name.empty();
  if (names.size() != targets.size() || empty)
    throw Error("--vmc-names '" + std::string(option) + "' is not vrm0, vrm1 or " + std::to_string(targets.size()) +
                " comma-separated blend shape names for a i u e o (e.g. MTH_A,MTH_I,MTH_U,MTH_E,MTH_O)");
  return names;
}

VmcSender::VmcSender(const VmcAddress& address, std::vector<std::string> blend_names)
    : names_(std::move(blend_names)), where_(address.host + ":" + address.port) {
  // liblo resolves the host at the first send and reports a failure there only as a number: resolve it here,
  // where the message can say what is wrong.
  addrinfo hints{}, *found = nullptr;
  hints.ai_socktype = SOCK_DGRAM;
  if (int failure = getaddrinfo(address.host.c_str(), address.port.c_str(), &hints, &found); failure != 0) {
    throw Error("--vmc " + where_ + ": cannot find host '" + address.host + "' (" + gai_strerror(failure) +
                "); give the receiving app's address, e.g. 127.0.0.1");
  }
  freeaddrinfo(found);
  address_ = lo_address_new(address.host.c_str(), address.port.c_str());
  if (!address_) {
    throw Error("--vmc " + where_ + ": cannot make an OSC address for it");
  }
}

VmcSender::~VmcSender() { lo_address_free(lo_address(address_)); }

void VmcSender::send(const StreamFrame& frame) {
  lo_bundle bundle = lo_bundle_new(LO_TT_IMMEDIATE);
  for (size_t n = 0; n < names_.size() && n < frame.weights.size(); ++n) {
    lo_message value = lo_message_new();
    lo_message_add_string(value, names_[n].c_str());
    lo_message_add_float(value, float(frame.weights[n]));
    lo_bundle_add_message(bundle, "/VMC/Ext/Blend/Val", value);
  }
  lo_bundle_add_message(bundle, "/VMC/Ext/Blend/Apply", lo_message_new());
  const int sent = lo_send_bundle(lo_address(address_), bundle);
  lo_bundle_free_recursive(bundle);
  if (sent < 0)
    throw Error("cannot send VMC to " + where_ + ": " + std::string(lo_address_errstr(lo_address(address_))) +
                "; check the address and that the network reaches it");
}

}  // namespace vocalip
