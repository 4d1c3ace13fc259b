#include "client_requests.h"

#include <algorithm>

namespace isocloud::cli {

namespace {

// Clients without running requests are forgotten beyond this many, so a
// long-lived server does not keep every page it ever served.
constexpr std::size_t remembered_clients = 1024;

}  // namespace

ClientRequests::Ticket::~Ticket() {
  if (owner_) owner_->finish(client_, seq_);
}

ClientRequests::Ticket ClientRequests::start(const std::string& client, std::uint64_t seq) {
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  if (client.empty()) return Ticket(nullptr, client, seq, std::move(cancel));
  const std::lock_guard lock(mutex_);
  if (clients_.size() > remembered_clients) std::erase_if(clients_, [](const auto& c) { return c.second.running.empty(); });
  Client& c = clients_[client];
  if (seq < c.newest) {
    cancel->store(true);
  } else {
    c.newest = seq;
    for (Running& r : c.running) {
      if (r.seq < seq) r.cancel->store(true);
    }
  }
  c.running.push_back({seq, cancel});
  return Ticket(this, client, seq, std::move(cancel));
}

void ClientRequests::finish(const std::string& client, std::uint64_t seq) {
  const std::lock_guard lock(mutex_);
  const auto found = clients_.find(client);
  if (found == clients_.end()) return;
  std::erase_if(found->second.running, [seq](const Running& r) { return r.seq == seq; });
}

}  // namespace isocloud::cli
