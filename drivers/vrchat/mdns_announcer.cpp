#include "drivers/vrchat/mdns_announcer.hpp"

#include <avahi-client/client.h>
#include <avahi-client/publish.h>
#include <avahi-common/alternative.h>
#include <avahi-common/error.h>
#include <avahi-common/malloc.h>
#include <avahi-common/thread-watch.h>

#include <mutex>

namespace sparsebody {

namespace {

class AvahiAnnouncer final : public MdnsAnnouncer {
 public:
  AvahiAnnouncer(std::string name, std::vector<MdnsService> services)
      : name_(std::move(name)), services_(std::move(services)) {}

  ~AvahiAnnouncer() override {
    if (poll_ != nullptr) avahi_threaded_poll_stop(poll_);
    if (client_ != nullptr) avahi_client_free(client_);  // frees the entry group too
    if (poll_ != nullptr) avahi_threaded_poll_free(poll_);
  }

  void run() {
    poll_ = avahi_threaded_poll_new();
    if (poll_ == nullptr) return set_state("failed: cannot start avahi's event loop");
    int error = 0;
    // NO_FAIL: without a daemon the client waits for one instead of failing.
    client_ = avahi_client_new(avahi_threaded_poll_get(poll_), AVAHI_CLIENT_NO_FAIL,
                               &AvahiAnnouncer::on_client, this, &error);
    if (client_ == nullptr)
      return set_state(std::string("failed: ") + avahi_strerror(error));
    if (avahi_threaded_poll_start(poll_) < 0) set_state("failed: cannot start avahi's thread");
  }

  std::string state() const override {
    std::lock_guard lock(mutex_);
    return state_;
  }
  bool announced() const override {
    std::lock_guard lock(mutex_);
    return announced_;
  }
  void describe(FixedText<>& out) const override {
    std::lock_guard lock(mutex_);
    out << state_;
  }

 private:
  void set_state(std::string s, bool announced = false) {
    std::lock_guard lock(mutex_);
    state_ = std::move(s);
    announced_ = announced;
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
      case AVAHI_CLIENT_S_RUNNING: add_services(); break;
      case AVAHI_CLIENT_S_COLLISION:
      case AVAHI_CLIENT_S_REGISTERING:
        if (group_ != nullptr) avahi_entry_group_reset(group_);
        set_state("waiting for avahi-daemon to register this host");
        break;
      case AVAHI_CLIENT_CONNECTING:
        set_state("waiting for avahi-daemon (not running: start it, or VRChat cannot find this "
                  "machine; point VRChat at it by address instead)");
        break;
      case AVAHI_CLIENT_FAILURE:
        group_ = nullptr;  // the client's failure frees its groups
        set_state(std::string("failed: ") + avahi_strerror(avahi_client_errno(c)));
        break;
    }
  }

  void group_changed(AvahiEntryGroup* g, AvahiEntryGroupState state) {
    switch (state) {
      case AVAHI_ENTRY_GROUP_ESTABLISHED: set_state("announced as \"" + name_ + "\"", true); break;
      case AVAHI_ENTRY_GROUP_COLLISION: {
        char* other = avahi_alternative_service_name(name_.c_str());
        name_ = other;
        avahi_free(other);
        avahi_entry_group_reset(g);
        add_services();
        break;
      }
      case AVAHI_ENTRY_GROUP_FAILURE:
        set_state(std::string("failed: ") +
                  avahi_strerror(avahi_client_errno(avahi_entry_group_get_client(g))));
        break;
      case AVAHI_ENTRY_GROUP_UNCOMMITED:
      case AVAHI_ENTRY_GROUP_REGISTERING: break;
    }
  }

  void add_services() {
    if (group_ == nullptr) group_ = avahi_entry_group_new(client_, &AvahiAnnouncer::on_group, this);
    if (group_ == nullptr)
      return set_state(std::string("failed: ") + avahi_strerror(avahi_client_errno(client_)));
    if (!avahi_entry_group_is_empty(group_)) return;
    for (const MdnsService& s : services_) {
      const int r = avahi_entry_group_add_service(group_, AVAHI_IF_UNSPEC, AVAHI_PROTO_UNSPEC,
                                                  AvahiPublishFlags{}, name_.c_str(),
                                                  s.type.c_str(), nullptr, nullptr, s.port, nullptr);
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
  AvahiThreadedPoll* poll_ = nullptr;
  AvahiClient* client_ = nullptr;
  AvahiEntryGroup* group_ = nullptr;
  mutable std::mutex mutex_;
  std::string state_ = "starting";
  bool announced_ = false;
};

}  // namespace

std::unique_ptr<MdnsAnnouncer> MdnsAnnouncer::start(const std::string& name,
                                                    std::vector<MdnsService> services) {
  auto a = std::make_unique<AvahiAnnouncer>(name, std::move(services));
  a->run();
  return a;
}

}  // namespace sparsebody
