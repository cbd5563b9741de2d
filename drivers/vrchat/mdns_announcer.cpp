#include "drivers/vrchat/mdns_announcer.hpp"

#include <avahi-client/client.h>
#include <avahi-client/publish.h>
#include <avahi-common/address.h>
#include <avahi-common/alternative.h>
#include <avahi-common/error.h>
#include <avahi-common/malloc.h>
#include <avahi-common/thread-watch.h>

#include <atomic>
#include <mutex>

namespace sparsebody {

namespace {

class AvahiAnnouncer final : public MdnsAnnouncer {
 public:
  AvahiAnnouncer(std::string name, std::vector<MdnsService> services, std::string address)
      : name_(std::move(name)), services_(std::move(services)), address_(std::move(address)) {}

  ~AvahiAnnouncer() override {
    if (poll_ != nullptr) avahi_threaded_poll_stop(poll_);
    if (client_ != nullptr) avahi_client_free(client_);  // frees the entry group too
    if (poll_ != nullptr) avahi_threaded_poll_free(poll_);
  }

  void run() {
    poll_ = avahi_threaded_poll_new();
    if (poll_ == nullptr) return set_state("failed: cannot start avahi's event loop");
    connect();
    if (client_ != nullptr && avahi_threaded_poll_start(poll_) < 0)
      set_state("failed: cannot start avahi's thread");
  }

  std::string state() const override {
    std::lock_guard lock(mutex_);
    return state_;
  }
  bool announced() const override { return announced_.load(std::memory_order_acquire); }
  void describe(FixedText<>& out) const override {
    std::lock_guard lock(mutex_);
    out << state_;
  }

 private:
  void set_state(std::string s, bool announced = false) {
    std::lock_guard lock(mutex_);
    state_ = std::move(s);
    announced_.store(announced, std::memory_order_release);
  }

  // NO_FAIL: without a daemon the client waits for one instead of failing.
  void connect() {
    int error = 0;
    client_ = avahi_client_new(avahi_threaded_poll_get(poll_), AVAHI_CLIENT_NO_FAIL,
                               &AvahiAnnouncer::on_client, this, &error);
    if (client_ == nullptr) set_state(std::string("failed: ") + avahi_strerror(error));
  }

  static void on_client(AvahiClient* c, AvahiClientState state, void* self) {
    static_cast<AvahiAnnouncer*>(self)->client_changed(c, state);
  }
  static void on_group(AvahiEntryGroup* g, AvahiEntryGroupState state, void* self) {
    static_cast<AvahiAnnouncer*>(self)->group_changed(g, state);
  }

  void client_changed(AvahiClient* c, AvahiClientState state) {
    client_ = c;  // the first call comes from inside avahi_client_new
    switch (state) {
      case AVAHI_CLIENT_S_RUNNING:
        add_services();
        break;
      case AVAHI_CLIENT_S_COLLISION:
      case AVAHI_CLIENT_S_REGISTERING:
        if (group_ != nullptr) avahi_entry_group_reset(group_);
        set_state("waiting for avahi-daemon to register this host");
        break;
      case AVAHI_CLIENT_CONNECTING:
        set_state("waiting for avahi-daemon (not running: start it, or VRChat cannot find us)");
        break;
      case AVAHI_CLIENT_FAILURE:
        if (avahi_client_errno(c) == AVAHI_ERR_DISCONNECTED) {
          // The daemon went away (a restart, an upgrade): a new client waits for it and
          // announces again, as avahi's own tools do.
          avahi_client_free(c);  // and its group
          client_ = nullptr;
          group_ = nullptr;
          set_state("waiting for avahi-daemon to come back");
          connect();
        } else {
          set_state(std::string("failed: ") + avahi_strerror(avahi_client_errno(c)));
        }
        break;
    }
  }

  void group_changed(AvahiEntryGroup* g, AvahiEntryGroupState state) {
    switch (state) {
      case AVAHI_ENTRY_GROUP_ESTABLISHED:
        set_state("announced as \"" + name_ + "\"", true);
        break;
      case AVAHI_ENTRY_GROUP_COLLISION: {  // the service name, or our host name, is taken
        char* other = avahi_alternative_service_name(name_.c_str());
        name_ = other;
        avahi_free(other);
        if (!host_.empty()) {
          char* other_host = avahi_alternative_host_name(host_label_.c_str());
          host_label_ = other_host;
          avahi_free(other_host);
        }
        avahi_entry_group_reset(g);
        add_services();
        break;
      }
      case AVAHI_ENTRY_GROUP_FAILURE:
        set_state(std::string("failed: ") +
                  avahi_strerror(avahi_client_errno(avahi_entry_group_get_client(g))));
        break;
      case AVAHI_ENTRY_GROUP_UNCOMMITED:
      case AVAHI_ENTRY_GROUP_REGISTERING:
        break;
    }
  }

  void add_services() {
    if (group_ == nullptr) group_ = avahi_entry_group_new(client_, &AvahiAnnouncer::on_group, this);
    if (group_ == nullptr)
      return set_state(std::string("failed: ") + avahi_strerror(avahi_client_errno(client_)));
    if (!avahi_entry_group_is_empty(group_)) return;
    const char* host = nullptr;  // this machine's own name and addresses
    if (!address_.empty()) {
      if (host_label_.empty())
        host_label_ = std::string(avahi_client_get_host_name(client_)) + "-sparsebody";
      host_ = host_label_ + ".local";
      AvahiAddress a{};
      if (avahi_address_parse(address_.c_str(), AVAHI_PROTO_INET, &a) == nullptr)
        return set_state("failed: " + address_ + " is not an IPv4 address");
      // No reverse (PTR) record: 127.0.0.1 is every machine's.
      const int r = avahi_entry_group_add_address(group_, AVAHI_IF_UNSPEC, AVAHI_PROTO_INET,
                                                  AVAHI_PUBLISH_NO_REVERSE, host_.c_str(), &a);
      if (r == AVAHI_ERR_COLLISION) return group_changed(group_, AVAHI_ENTRY_GROUP_COLLISION);
      if (r < 0) return set_state("failed: " + host_ + ": " + avahi_strerror(r));
      host = host_.c_str();
    }
    for (const MdnsService& s : services_) {
      const int r = avahi_entry_group_add_service(group_, AVAHI_IF_UNSPEC, AVAHI_PROTO_UNSPEC,
                                                  AvahiPublishFlags{}, name_.c_str(),
                                                  s.type.c_str(), nullptr, host, s.port, nullptr);
      if (r == AVAHI_ERR_COLLISION) {
        group_changed(group_, AVAHI_ENTRY_GROUP_COLLISION);
        return;
      }
      if (r < 0) return set_state("failed: " + s.type + ": " + avahi_strerror(r));
    }
    if (const int r = avahi_entry_group_commit(group_); r < 0)
      set_state(std::string("failed: ") + avahi_strerror(r));
    else
      set_state("announcing as \"" + name_ + "\"");
  }

  std::string name_;
  std::vector<MdnsService> services_;
  std::string address_;
  std::string host_label_;  // "<host>-sparsebody", with an address of our own
  std::string host_;        // host_label_ + ".local"
  AvahiThreadedPoll* poll_ = nullptr;
  AvahiClient* client_ = nullptr;
  AvahiEntryGroup* group_ = nullptr;
  mutable std::mutex mutex_;
  std::string state_ = "starting";
  std::atomic<bool> announced_{false};
};

}  // namespace

std::unique_ptr<MdnsAnnouncer> MdnsAnnouncer::start(const std::string& name,
                                                    std::vector<MdnsService> services,
                                                    const std::string& address) {
  auto a = std::make_unique<AvahiAnnouncer>(name, std::move(services), address);
  a->run();
  return a;
}

}  // namespace sparsebody
