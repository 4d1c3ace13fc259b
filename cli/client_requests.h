// The running requests of each viewer page, so that a newer request of a
// page cancels its older ones ("a newer view cancels the server work for an
// older one"): requests carry client=ID&seq=N, and starting one with a
// greater seq sets the cancel flags of the client's requests with smaller ones.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace isocloud::cli {

class ClientRequests {
  struct Running {
    std::uint64_t seq;
    std::shared_ptr<std::atomic<bool>> cancel;
  };
  struct Client {
    std::uint64_t newest = 0;
    std::vector<Running> running;
  };

 public:
  class Ticket {
   public:
    Ticket(ClientRequests* owner, std::string client, std::shared_ptr<std::atomic<bool>> cancel)
        : owner_(owner), client_(std::move(client)), cancel_(std::move(cancel)) {}
    Ticket(Ticket&& other) noexcept
        : owner_(std::exchange(other.owner_, nullptr)), client_(std::move(other.client_)), cancel_(other.cancel_) {}
    Ticket& operator=(Ticket&&) = delete;
    ~Ticket();
    // Polled by the request's work; set when a newer request of the client starts.
    const std::atomic<bool>* flag() const { return cancel_.get(); }

   private:
    ClientRequests* owner_;
    std::string client_;
    std::shared_ptr<std::atomic<bool>> cancel_;
  };

  // A request of `client` (empty: of none, cancelled only by cancel_all)
  // numbered `seq`. One older than a request the client already started,
  // or one after cancel_all, starts cancelled.
  Ticket start(const std::string& client, std::uint64_t seq);
  // Cancels every running request and every later one (the server stopping).
  void cancel_all();

 private:
  void finish(const std::string& client, const std::atomic<bool>* cancel);

  std::mutex mutex_;
  std::map<std::string, Client> clients_;  // "": the requests of no client
  bool stopping_ = false;
};

}  // namespace isocloud::cli
