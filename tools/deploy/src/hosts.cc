#include "etde/deploy/hosts.h"

#include <arpa/inet.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "etde/io/errors.h"

namespace etde::deploy {
namespace {

using io::ConfigError;

// "FILE:LINE: KEY: WHAT"
[[noreturn]] void Fail(const std::string& source, const YAML::Node& at, const std::string& key,
                       const std::string& what) {
  std::string where = source;
  if (at.IsDefined() && at.Mark().line >= 0) where += ":" + std::to_string(at.Mark().line + 1);
  throw ConfigError(where + ": " + key + ": " + what);
}

void RequireMap(const std::string& src, const YAML::Node& n, const std::string& key) {
  if (!n.IsMap()) Fail(src, n, key, "must be a mapping (key: value lines)");
}

void OnlyKeys(const std::string& src, const YAML::Node& map, const std::string& key,
              const std::set<std::string>& allowed) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(src, kv.first, key + "." + k, "unknown key (allowed: " + list + ")");
    }
  }
}

std::string Scalar(const std::string& src, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) Fail(src, n, key, "must be a single value");
  return n.as<std::string>();
}

// Names that go into XML attributes and file names: no quoting needed anywhere.
std::string Name(const std::string& src, const YAML::Node& n, const std::string& key) {
  const std::string s = Scalar(src, n, key);
  static const std::regex kName("[A-Za-z0-9][A-Za-z0-9_.:-]{0,62}");
  if (!std::regex_match(s, kName)) {
    Fail(src, n, key, "'" + s + "' is not a valid name (letters, digits, '_', '.', ':', '-')");
  }
  return s;
}

std::string Size(const std::string& src, const YAML::Node& n, const std::string& key) {
  const std::string s = Scalar(src, n, key);
  static const std::regex kSize("[0-9]+(B|kB|KiB|MB|MiB|GB|GiB)");
  if (!std::regex_match(s, kSize)) {
    Fail(src, n, key, "'" + s + "' is not a size (write e.g. 65500B, 4MiB)");
  }
  return s;
}

std::string Duration(const std::string& src, const YAML::Node& n, const std::string& key) {
  const std::string s = Scalar(src, n, key);
  static const std::regex kDuration("[0-9]+(\\.[0-9]+)?(ns|us|ms|s|min|hr|day)");
  if (!std::regex_match(s, kDuration)) {
    Fail(src, n, key, "'" + s + "' is not a duration (write e.g. 2s, 500ms)");
  }
  return s;
}

int Int(const std::string& src, const YAML::Node& n, const std::string& key, int lo, int hi) {
  const std::string s = Scalar(src, n, key);
  try {
    std::size_t used = 0;
    const int v = std::stoi(s, &used);
    if (used == s.size() && v >= lo && v <= hi) return v;
  } catch (const std::exception&) {
  }
  Fail(src, n, key,
       "'" + s + "' is not an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
}

void ReadCyclone(const std::string& src, const YAML::Node& n, const std::string& key,
                 CycloneSettings& c) {
  RequireMap(src, n, key);
  OnlyKeys(src, n, key,
           {"max_message_size", "socket_receive_buffer_min", "socket_send_buffer", "lease_duration",
            "max_auto_participant_index"});
  if (n["max_message_size"]) {
    c.max_message_size = Size(src, n["max_message_size"], key + ".max_message_size");
  }
  if (n["socket_receive_buffer_min"]) {
    c.socket_receive_buffer_min =
        Size(src, n["socket_receive_buffer_min"], key + ".socket_receive_buffer_min");
  }
  if (n["socket_send_buffer"]) {
    c.socket_send_buffer = Size(src, n["socket_send_buffer"], key + ".socket_send_buffer");
  }
  if (n["lease_duration"]) {
    c.lease_duration = Duration(src, n["lease_duration"], key + ".lease_duration");
  }
  if (n["max_auto_participant_index"]) {
    c.max_auto_participant_index =
        Int(src, n["max_auto_participant_index"], key + ".max_auto_participant_index", 1, 120);
  }
}

bool IsIpv4(const std::string& s) {
  in_addr a;
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

}  // namespace

const std::vector<std::string>& KnownComponents() {
  static const std::vector<std::string> k = {"camera", "pose", "elbow", "tee", "monitor", "tether"};
  return k;
}

const Interface* Host::On(const std::string& network) const {
  for (const Interface& i : interfaces) {
    if (i.network == network) return &i;
  }
  return nullptr;
}

const Network* Deployment::FindNetwork(const std::string& name) const {
  for (const Network& n : networks) {
    if (n.name == name) return &n;
  }
  return nullptr;
}

const Host* Deployment::FindHost(const std::string& name) const {
  for (const Host& h : hosts) {
    if (h.name == name) return &h;
  }
  return nullptr;
}

Deployment ParseDeployment(const std::string& yaml_text, const std::string& source) {
  const std::string& src = source;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(src + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  Deployment d;
  d.source = source;
  if (!root.IsMap()) {
    throw ConfigError(src +
                      ": expected a mapping with 'networks' and 'hosts' (see deploy/hosts.yaml)");
  }
  OnlyKeys(src, root, "(top level)", {"cyclone", "networks", "hosts"});
  CycloneSettings system;
  if (root["cyclone"]) ReadCyclone(src, root["cyclone"], "cyclone", system);

  const YAML::Node networks = root["networks"];
  if (!networks) throw ConfigError(src + ": networks: missing (name each network and its domain)");
  RequireMap(src, networks, "networks");
  std::set<int> domains;
  for (const auto& kv : networks) {
    Network n;
    n.name = Name(src, kv.first, "networks");
    const std::string key = "networks." + n.name;
    RequireMap(src, kv.second, key);
    OnlyKeys(src, kv.second, key, {"domain", "description", "cyclone"});
    if (!kv.second["domain"]) Fail(src, kv.second, key + ".domain", "missing (a DDS domain id)");
    n.domain = Int(src, kv.second["domain"], key + ".domain", 0, 230);
    if (!domains.insert(n.domain).second) {
      Fail(src, kv.second["domain"], key + ".domain",
           "domain " + std::to_string(n.domain) +
               " is used by another network: each network needs its own (a host on two "
               "networks would otherwise join them into one)");
    }
    if (kv.second["description"]) {
      n.description = Scalar(src, kv.second["description"], key + ".description");
    }
    n.cyclone = system;
    if (kv.second["cyclone"]) ReadCyclone(src, kv.second["cyclone"], key + ".cyclone", n.cyclone);
    d.networks.push_back(n);
  }
  if (d.networks.empty()) throw ConfigError(src + ": networks: at least one network is needed");

  const YAML::Node hosts = root["hosts"];
  if (!hosts) throw ConfigError(src + ": hosts: missing (each machine, its interfaces, what runs)");
  RequireMap(src, hosts, "hosts");
  std::map<std::string, std::string> address_owner;  // address -> host.network
  for (const auto& kv : hosts) {
    Host h;
    h.name = Name(src, kv.first, "hosts");
    const std::string key = "hosts." + h.name;
    RequireMap(src, kv.second, key);
    OnlyKeys(src, kv.second, key, {"interfaces", "run"});
    const YAML::Node ifs = kv.second["interfaces"];
    if (!ifs) Fail(src, kv.second, key + ".interfaces", "missing (network: {name, address})");
    RequireMap(src, ifs, key + ".interfaces");
    for (const auto& ikv : ifs) {
      Interface i;
      i.network = Name(src, ikv.first, key + ".interfaces");
      const std::string ikey = key + ".interfaces." + i.network;
      if (!d.FindNetwork(i.network)) {
        Fail(src, ikv.first, ikey, "no such network (declare it under 'networks')");
      }
      RequireMap(src, ikv.second, ikey);
      OnlyKeys(src, ikv.second, ikey, {"name", "address"});
      if (!ikv.second["name"]) Fail(src, ikv.second, ikey + ".name", "missing (e.g. eth0)");
      if (!ikv.second["address"]) {
        Fail(src, ikv.second, ikey + ".address", "missing (the interface's IPv4 address)");
      }
      i.name = Name(src, ikv.second["name"], ikey + ".name");
      if (i.name.size() > 15) {
        Fail(src, ikv.second["name"], ikey + ".name",
             "'" + i.name + "' is longer than Linux's 15-character interface names");
      }
      i.address = Scalar(src, ikv.second["address"], ikey + ".address");
      if (!IsIpv4(i.address)) {
        Fail(src, ikv.second["address"], ikey + ".address",
             "'" + i.address + "' is not an IPv4 address (write a.b.c.d)");
      }
      const auto [it, fresh] = address_owner.emplace(i.address, h.name + "." + i.network);
      if (!fresh) {
        Fail(src, ikv.second["address"], ikey + ".address",
             i.address + " is already " + it->second + "'s address");
      }
      h.interfaces.push_back(i);
    }
    if (h.interfaces.empty()) Fail(src, ifs, key + ".interfaces", "a host needs an interface");
    const YAML::Node run = kv.second["run"];
    if (!run) Fail(src, kv.second, key + ".run", "missing (network: [components])");
    RequireMap(src, run, key + ".run");
    for (const auto& rkv : run) {
      const std::string net = Name(src, rkv.first, key + ".run");
      const std::string rkey = key + ".run." + net;
      if (!h.On(net)) {
        Fail(src, rkv.first, rkey,
             "the host has no interface on network '" + net + "' (add it under interfaces)");
      }
      if (!rkv.second.IsSequence()) Fail(src, rkv.second, rkey, "must be a list of components");
      auto& list = h.run[net];
      for (const auto& c : rkv.second) {
        const std::string comp = Scalar(src, c, rkey);
        const auto& known = KnownComponents();
        if (std::find(known.begin(), known.end(), comp) == known.end()) {
          std::string names;
          for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
          Fail(src, c, rkey, "unknown component '" + comp + "' (known: " + names + ")");
        }
        if (std::find(list.begin(), list.end(), comp) != list.end()) {
          Fail(src, c, rkey, "component '" + comp + "' listed twice");
        }
        list.push_back(comp);
      }
    }
    // The tether relay joins two networks on its host: it must be listed on both.
    int relay_networks = 0;
    for (const auto& [net, list] : h.run) {
      relay_networks += std::count(list.begin(), list.end(), "tether") > 0;
    }
    if (relay_networks == 1) {
      Fail(src, run, key + ".run",
           "component 'tether' relays between two networks: list it under both the on-board "
           "network and the tether network of this host");
    }
    d.hosts.push_back(h);
  }
  if (d.hosts.empty()) throw ConfigError(src + ": hosts: at least one host is needed");
  for (const Network& n : d.networks) {
    bool used = false;
    for (const Host& h : d.hosts) used = used || h.On(n.name) != nullptr;
    if (!used) {
      throw ConfigError(src + ": networks." + n.name + ": no host has an interface on it");
    }
  }
  return d;
}

Deployment LoadDeployment(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the deployment description");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseDeployment(ss.str(), path);
}

std::string ProfileFileName(const Host& host, const Network& network) {
  return host.name + "-" + network.name + ".xml";
}

std::string RenderProfile(const Deployment& d, const Host& host, const Network& network) {
  const Interface* self = host.On(network.name);
  if (self == nullptr) {
    throw ConfigError(d.source + ": host " + host.name + " has no interface on " + network.name);
  }
  const CycloneSettings& c = network.cyclone;
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- Generated by etde-deploy from " << d.source << ": host " << host.name << ", network "
    << network.name << " (domain " << network.domain << ").\n"
    << "     Do not edit: change the deployment description and regenerate.\n";
  const auto run = host.run.find(network.name);
  if (run != host.run.end()) {
    x << "     Components on this host and network:";
    for (const auto& comp : run->second) x << " etde-" << comp;
    x << "\n";
  }
  x << "     Interface " << self->name << " only, no multicast: discovery is unicast to every "
    << "host of the network. -->\n"
    << "<CycloneDDS xmlns=\"https://cdds.io/config\">\n"
    << "  <Domain Id=\"any\">\n"
    << "    <General>\n"
    << "      <Interfaces>\n"
    << "        <NetworkInterface name=\"" << self->name << "\" address=\"" << self->address
    << "\"/>\n"
    << "      </Interfaces>\n"
    << "      <AllowMulticast>false</AllowMulticast>\n"
    << "      <MaxMessageSize>" << c.max_message_size << "</MaxMessageSize>\n"
    << "    </General>\n"
    << "    <Discovery>\n"
    << "      <ParticipantIndex>auto</ParticipantIndex>\n"
    << "      <MaxAutoParticipantIndex>" << c.max_auto_participant_index
    << "</MaxAutoParticipantIndex>\n"
    << "      <Peers>\n";
  for (const Host& h : d.hosts) {
    if (const Interface* i = h.On(network.name)) {
      x << "        <Peer address=\"" << i->address << "\"/>  <!-- " << h.name
        << (&h == &host ? " (this host)" : "") << " -->\n";
    }
  }
  x << "      </Peers>\n"
    << "      <LeaseDuration>" << c.lease_duration << "</LeaseDuration>\n"
    << "    </Discovery>\n"
    << "    <Internal>\n"
    << "      <SocketReceiveBufferSize min=\"" << c.socket_receive_buffer_min << "\"/>\n"
    << "      <SocketSendBufferSize min=\"" << c.socket_send_buffer << "\"/>\n"
    << "    </Internal>\n"
    << "    <Tracing>\n"
    << "      <Verbosity>warning</Verbosity>\n"
    << "      <OutputFile>stderr</OutputFile>\n"
    << "    </Tracing>\n"
    << "  </Domain>\n"
    << "</CycloneDDS>\n";
  return x.str();
}

}  // namespace etde::deploy
