#include "client_requests.h"

#include <algorithm>

namespace isocloud::cli {

namespace {

// Clients without running requests are forgotten beyond this many, so a
// long-lived server does not keep every page it ever served.
constexpr std::size_t remembered_clients = 1024;

}  // namespace

ClientRequests::Ticket::~Ticket() {
  if (owner_) owner_->finish(client_, cancel_.get());
}

ClientRequests::Ticket ClientRequests::start(const std::string& client, std::uint64_t seq) {
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  const std::lock_guard lock(mutex_);
  if (clients_.size() > remembered_clients) std::erase_if(clients_, [](const auto& c) { return c.second.running.empty(); });
  Client& c = clients_[client];
  if (stopping_ || (!client.empty() && seq < c.newest)) {
    cancel->store(true);
  } else if (!client.empty()) {
    c.newest = seq;
    for (Running& r : c.running) {
      if (r.seq < seq) r.cancel->store(true);
    }
  }
  c.running.push_back({seq, cancel});
  return Ticket(this, client, std::move(cancel));
}

void ClientRequests::cancel_all() {
  const std::lock_guard lock(mutex_);
  stopping_ = true;
  for (auto& [name, c] : clients_) {
    for (Running& r : c.running) r.cancel->store(true);
  }
}

void ClientRequests::finish(const std::string& client, const std::atomic<bool>* cancel) {
  const std::lock_guard lock(mutex_);
  const auto found = clients_.find(client);
  if (found == clients_.end()) return;
  auto& running = found->second.running;
  const auto it = std::find_if(running.begin(), running.end(), [cancel](const Running& r) { return r.cancel.get() == cancel; });
  if (it != running.end()) running.erase(it);
}

}  // namespace isocloud::cli
