#include "stream/vmc_sender.h"

#include <lo/lo.h>
#include <netdb.h>
#include <sys/socket.h>

#include <map>

#include "core/error.h"
#include "core/shared_library.h"

namespace vocalip {
namespace {

// liblo is opened on first use, not linked: only `stream --vmc` sends OSC, and loading it (with its threads
// library) cost every other run about 1.5 ms. It is never closed.
struct Liblo {
  decltype(&lo_address_new) address_new = nullptr;
  decltype(&lo_address_free) address_free = nullptr;
  decltype(&lo_address_errstr) address_errstr = nullptr;
  decltype(&lo_bundle_new) bundle_new = nullptr;
  decltype(&lo_bundle_add_message) bundle_add_message = nullptr;
  decltype(&lo_bundle_free_recursive) bundle_free_recursive = nullptr;
  decltype(&lo_message_new) message_new = nullptr;
  decltype(&lo_message_add_string) message_add_string = nullptr;
  decltype(&lo_message_add_float) message_add_float = nullptr;
  decltype(&lo_send_bundle) send_bundle = nullptr;
  bool loaded = false;

  // Throws Error if liblo cannot be loaded.
  static const Liblo& get() {
    static const Liblo library;
    if (!library.loaded) throw Error(std::string("cannot load liblo's library ") + VOCALIP_LIBLO_SONAME + "; install liblo7");
    return library;
  }

 private:
  Liblo() {
    const SharedLibrary library(VOCALIP_LIBLO_SONAME);
    auto symbol = [&library](auto& function, const char* name) { return library.bind(function, name); };
    loaded = symbol(address_new, "lo_address_new") && symbol(address_free, "lo_address_free") &&
             symbol(address_errstr, "lo_address_errstr") && symbol(bundle_new, "lo_bundle_new") &&
             symbol(bundle_add_message, "lo_bundle_add_message") && symbol(bundle_free_recursive, "lo_bundle_free_recursive") &&
             symbol(message_new, "lo_message_new") && symbol(message_add_string, "lo_message_add_string") &&
             symbol(message_add_float, "lo_message_add_float") && symbol(send_bundle, "lo_send_bundle");
  }
};

}  // namespace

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
  address_ = Liblo::get().address_new(address.host.c_str(), address.port.c_str());
  if (!address_) {
    throw Error("--vmc " + where_ + ": cannot make an OSC address for it");
  }
}

VmcSender::~VmcSender() { Liblo::get().address_free(lo_address(address_)); }

void VmcSender::send(const StreamFrame& frame) {
  const Liblo& lo = Liblo::get();
  lo_bundle bundle = lo.bundle_new(LO_TT_IMMEDIATE);
  for (size_t n = 0; n < names_.size() && n < frame.weights.size(); ++n) {
    lo_message value = lo.message_new();
    lo.message_add_string(value, names_[n].c_str());
    lo.message_add_float(value, float(frame.weights[n]));
    lo.bundle_add_message(bundle, "/VMC/Ext/Blend/Val", value);
  }
  lo.bundle_add_message(bundle, "/VMC/Ext/Blend/Apply", lo.message_new());
  const int sent = lo.send_bundle(lo_address(address_), bundle);
  lo.bundle_free_recursive(bundle);
  if (sent < 0)
    throw Error("cannot send VMC to " + where_ + ": " + std::string(lo.address_errstr(lo_address(address_))) +
                "; check the address and that the network reaches it");
}

}  // namespace vocalip
