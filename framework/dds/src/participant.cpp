#include "dfg/dds/participant.hpp"

#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace dfg::dds {

dds_return_t check(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error("dds: " + what + ": " + dds_strretcode(rc));
  return rc;
}

std::string topic_name(const std::string& node, const std::string& port, bool ros2) {
  std::string n = std::string(ros2 ? "rt/" : "") + "dfg/" + node + "/" + port;
  for (char& c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/')) c = '_';
  return n;
}

struct Participant::Domain {
  dds_entity_t handle = 0;  // 0: the domain existed already (not ours to delete)
  int id = 0;
  std::string config;
  ~Domain() {
    if (handle > 0) dds_delete(handle);
  }
};

namespace {
std::mutex g_domains_mu;
std::map<int, std::weak_ptr<Participant::Domain>>& domains() {
  static std::map<int, std::weak_ptr<Participant::Domain>> d;
  return d;
}
}  // namespace

Participant::Participant(const HostSettings& settings, const std::string& name)
    : settings_(settings) {
  {
    std::lock_guard<std::mutex> lock(g_domains_mu);
    auto& slot = domains()[settings.domain];
    domain_ = slot.lock();
    std::string config = cyclone_config(settings);
    if (!domain_) {
      domain_ = std::make_shared<Domain>();
      domain_->id = settings.domain;
      domain_->config = config;
      dds_entity_t d =
          dds_create_domain(static_cast<dds_domainid_t>(settings.domain), config.c_str());
      if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET)
        throw std::runtime_error("dds: cannot create domain " + std::to_string(settings.domain) +
                                 " for host '" + settings.host + "': " + dds_strretcode(d) +
                                 " (config: " + config + ")");
      domain_->handle = d > 0 ? d : 0;
      slot = domain_;
    }
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_entity_name(qos, name.c_str());
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(settings.domain), qos, nullptr);
  dds_delete_qos(qos);
  if (participant_ < 0)
    throw std::runtime_error(
        "dds: cannot create a participant in domain " + std::to_string(settings.domain) + ": " +
        dds_strretcode(participant_) +
        (settings.security.enabled()
             ? " (DDS Security refused this host's files: Cyclone's log line above says why; "
               "the permissions must grant this certificate's subject on this domain)"
             : ""));
  dds_qos_t* pq = dds_create_qos();
  if (!settings.partitions.empty()) {
    std::vector<const char*> names;
    for (const auto& p : settings.partitions) names.push_back(p.c_str());
    dds_qset_partition(pq, static_cast<uint32_t>(names.size()), names.data());
  }
  publisher_ = dds_create_publisher(participant_, pq, nullptr);
  subscriber_ = dds_create_subscriber(participant_, pq, nullptr);
  dds_delete_qos(pq);
  if (publisher_ < 0 || subscriber_ < 0) {
    dds_return_t rc = publisher_ < 0 ? publisher_ : subscriber_;
    dds_delete(participant_);
    participant_ = 0;
    throw std::runtime_error("dds: cannot create a publisher/subscriber for host '" +
                             settings.host + "': " + dds_strretcode(rc));
  }
}

Participant::~Participant() {
  if (participant_ > 0) dds_delete(participant_);
  std::lock_guard<std::mutex> lock(g_domains_mu);
  domain_.reset();  // the last participant of the domain deletes it
}

dds_entity_t Participant::topic(const std::string& name, const dds_topic_descriptor_t* type) {
  dds_entity_t t = dds_create_topic(participant_, type, name.c_str(), nullptr, nullptr);
  if (t < 0)
    throw std::runtime_error(
        "dds: cannot create topic '" + name + "' of type " + type->m_typename + ": " +
        dds_strretcode(t) +
        (t == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY
             ? " (this host's grant in the permissions document lists the topic neither to "
               "publish nor to subscribe: make the permissions for this graph again, "
               "tools/dds_security/make_security.sh)"
             : ""));
  return t;
}

}  // namespace dfg::dds
