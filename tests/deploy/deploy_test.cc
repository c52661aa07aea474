// etde-deploy's profiles, parsed as XML and checked against the deployment description they
// were made from (deploy/hosts.yaml, deploy/lab/hosts.yaml), and its errors for bad YAML.
#include <gtest/gtest.h>
#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "etde/deploy/hosts.h"
#include "etde/io/errors.h"

namespace etde::deploy {
namespace {

const tinyxml2::XMLElement* Path(const tinyxml2::XMLElement* e,
                                 std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (e == nullptr) return nullptr;
    e = e->FirstChildElement(n);
  }
  return e;
}

std::string Text(const tinyxml2::XMLElement* e) {
  return e != nullptr && e->GetText() != nullptr ? e->GetText() : "";
}

// Every profile of `file`, checked against the YAML read independently with yaml-cpp.
void CheckProfiles(const std::string& file) {
  const Deployment d = LoadDeployment(file);
  const YAML::Node y = YAML::LoadFile(file);
  int profiles = 0;
  for (const auto& hkv : y["hosts"]) {
    const std::string host_name = hkv.first.as<std::string>();
    const Host* host = d.FindHost(host_name);
    ASSERT_NE(host, nullptr) << host_name;
    for (const auto& ikv : hkv.second["interfaces"]) {
      const std::string net_name = ikv.first.as<std::string>();
      const Network* net = d.FindNetwork(net_name);
      ASSERT_NE(net, nullptr);
      const std::string xml = RenderProfile(d, *host, *net);
      tinyxml2::XMLDocument doc;
      ASSERT_EQ(doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS) << xml;
      ++profiles;
      const auto* domain = Path(doc.RootElement(), {"Domain"});
      ASSERT_NE(domain, nullptr);
      EXPECT_STREQ(doc.RootElement()->Name(), "CycloneDDS");
      EXPECT_STREQ(domain->Attribute("Id"), "any");
      // The interface by name and address, and nothing else.
      const auto* ifs = Path(domain, {"General", "Interfaces"});
      ASSERT_NE(ifs, nullptr);
      const auto* ni = ifs->FirstChildElement("NetworkInterface");
      ASSERT_NE(ni, nullptr);
      EXPECT_EQ(ni->NextSiblingElement(), nullptr) << "one interface per profile";
      EXPECT_EQ(std::string(ni->Attribute("name")), ikv.second["name"].as<std::string>());
      EXPECT_EQ(std::string(ni->Attribute("address")), ikv.second["address"].as<std::string>());
      EXPECT_EQ(Text(Path(domain, {"General", "AllowMulticast"})), "false");
      // Peers: exactly the addresses of every host on this network.
      std::set<std::string> want, got;
      for (const auto& other : y["hosts"]) {
        if (other.second["interfaces"][net_name]) {
          want.insert(other.second["interfaces"][net_name]["address"].as<std::string>());
        }
      }
      for (const auto* p = Path(domain, {"Discovery", "Peers", "Peer"}); p != nullptr;
           p = p->NextSiblingElement("Peer")) {
        got.insert(p->Attribute("address"));
      }
      EXPECT_EQ(got, want) << host_name << " on " << net_name;
      // Sizes: the network's own value, else the system's.
      auto setting = [&](const char* key) {
        const YAML::Node own = y["networks"][net_name]["cyclone"];
        if (own && own[key]) return own[key].as<std::string>();
        return y["cyclone"][key].as<std::string>();
      };
      EXPECT_EQ(Text(Path(domain, {"General", "MaxMessageSize"})), setting("max_message_size"));
      EXPECT_EQ(Text(Path(domain, {"Discovery", "LeaseDuration"})), setting("lease_duration"));
      const auto* rcv = Path(domain, {"Internal", "SocketReceiveBufferSize"});
      ASSERT_NE(rcv, nullptr);
      EXPECT_EQ(std::string(rcv->Attribute("min")), setting("socket_receive_buffer_min"));
      const auto* snd = Path(domain, {"Internal", "SocketSendBufferSize"});
      ASSERT_NE(snd, nullptr);
      EXPECT_EQ(std::string(snd->Attribute("min")), setting("socket_send_buffer"));
      EXPECT_EQ(Text(Path(domain, {"Discovery", "MaxAutoParticipantIndex"})),
                setting("max_auto_participant_index"));
    }
  }
  EXPECT_GE(profiles, 4);
}

TEST(Deploy, PigProfilesMatchTheDescription) {
  CheckProfiles(std::string(ETDE_SOURCE_DIR) + "/deploy/hosts.yaml");
}

TEST(Deploy, LabProfilesMatchTheDescription) {
  CheckProfiles(std::string(ETDE_SOURCE_DIR) + "/deploy/lab/hosts.yaml");
}

// The error names the file, the line and the key.
std::string ErrorOf(const std::string& yaml) {
  try {
    ParseDeployment(yaml, "test.yaml");
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kGood = R"(networks:
  onboard: {domain: 0}
  tether: {domain: 1}
hosts:
  a:
    interfaces:
      onboard: {name: eth0, address: 10.0.0.1}
      tether: {name: eth1, address: 10.0.1.1}
    run:
      onboard: [pose, tether]
      tether: [tether]
  b:
    interfaces:
      tether: {name: eth0, address: 10.0.1.2}
    run:
      tether: [monitor]
)";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST(Deploy, BadDescriptionsAreConfigErrors) {
  EXPECT_EQ(ErrorOf(kGood), "");
  EXPECT_NE(ErrorOf("hosts: [a, b\n").find("test.yaml:"), std::string::npos);
  EXPECT_NE(ErrorOf("hosts: [a, b\n").find("not valid YAML"), std::string::npos);
  const std::string bad_addr = ErrorOf(Replace(kGood, "10.0.1.2", "10.0.1.300"));
  EXPECT_NE(bad_addr.find("test.yaml:14"), std::string::npos) << bad_addr;
  EXPECT_NE(bad_addr.find("hosts.b.interfaces.tether.address"), std::string::npos) << bad_addr;
  EXPECT_NE(bad_addr.find("not an IPv4 address"), std::string::npos) << bad_addr;
  EXPECT_NE(ErrorOf(Replace(kGood, "10.0.1.2", "10.0.1.1")).find("already a.tether's address"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "[monitor]", "[monitr]")).find("unknown component 'monitr'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "tether: {domain: 1}", "tether: {domain: 0}"))
                .find("used by another network"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "      tether: [tether]\n", "")).find("list it under both"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(Replace(kGood, "run:\n      tether: [monitor]", "run:\n      onboard: [monitor]"))
          .find("no interface on network 'onboard'"),
      std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "name: eth1", "nme: eth1")).find("unknown key"),
            std::string::npos);
}

}  // namespace
}  // namespace etde::deploy
