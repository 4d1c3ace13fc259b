// `isocloud view` started for a test on a free port, and stopped with Ctrl-C
// (SIGINT) at the end; requests go through cpp-httplib's client.
#pragma once

#include <string>

#include <httplib.h>

namespace isocloud::testing {

class ViewServerProcess {
 public:
  // Starts `isocloud view ARGUMENTS --port 0` and reads the URL it prints.
  explicit ViewServerProcess(const std::string& arguments = "");
  ~ViewServerProcess();
  ViewServerProcess(const ViewServerProcess&) = delete;
  ViewServerProcess& operator=(const ViewServerProcess&) = delete;

  const std::string& url() const { return url_; }  // "http://127.0.0.1:PORT/"
  int port() const { return port_; }
  // A client of the server, with long timeouts for slow requests.
  httplib::Client client() const;
  // Sends SIGINT and waits: the exit status (-1 if it did not exit normally).
  int interrupt();

 private:
  int pid_ = -1;
  std::string url_;
  int port_ = 0;
};

}  // namespace isocloud::testing
