#pragma once
// The viewer's HTTP and WebSocket server (civetweb): the page's files from one directory, and
// frames pushed to every page on /ws. Pushing never waits for a page: each page has its own
// sender thread and a one-frame mailbox, so a slow page (or link) gets only the newest frame and
// holds up nobody else; the LCM side never waits on the network at all.
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tools/viz/listen_address.hpp"

struct mg_context;
struct mg_connection;

namespace cosmik::viz {

class WebServer {
 public:
  /// Text a page sends (the log player's seek and play requests). Called on a server thread.
  using OnPageText = std::function<void(const std::string&)>;

  /// Serves `document_root` on `listen`. Throws std::runtime_error with civetweb's reason when it
  /// cannot bind.
  WebServer(const ListenAddress& listen, const std::string& document_root, OnPageText on_page_text);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// Hands `frame` to every connected page, replacing a frame a page has not taken yet.
  void publish(const std::string& frame);

  /// The port bound (the one asked for, or the one picked for port 0).
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] int pages() const;
  /// Frames replaced in a mailbox before their page took them, since start.
  [[nodiscard]] std::int64_t framesSkipped() const;

 private:
  struct Page;  ///< one WebSocket connection, its mailbox and its sender thread

  static int onConnect(const mg_connection* conn, void* self);
  static void onReady(mg_connection* conn, void* self);
  static int onData(mg_connection* conn, int flags, char* data, std::size_t len, void* self);
  static void onClose(const mg_connection* conn, void* self);

  static constexpr int kMaxPages = 8;

  OnPageText on_page_text_;
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<Page>> pages_;
  std::int64_t skipped_closed_ = 0;  ///< framesSkipped of pages that have gone
  mg_context* ctx_ = nullptr;
  int port_ = 0;
};

}  // namespace cosmik::viz
