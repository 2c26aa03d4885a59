#include "tools/viz/web_server.hpp"

#include <civetweb.h>

#include <algorithm>
#include <condition_variable>
#include <stdexcept>
#include <thread>

namespace cosmik::viz {

struct WebServer::Page {
  mg_connection* conn = nullptr;
  std::mutex mutex;
  std::condition_variable wake;
  std::string mailbox;      ///< the newest frame not sent yet
  bool full = false;
  bool closed = false;
  std::int64_t skipped = 0;
  std::thread sender;

  void send() {
    std::unique_lock lock(mutex);
    while (true) {
      wake.wait(lock, [&] { return full || closed; });
      if (closed) return;
      std::string frame = std::move(mailbox);
      full = false;
      lock.unlock();
      // civetweb itself writes on this connection too (pongs, the close frame): hold its lock.
      mg_lock_connection(conn);
      const int sent = mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, frame.data(), frame.size());
      mg_unlock_connection(conn);
      lock.lock();
      if (sent <= 0) return;  // the page has gone; onClose joins us
    }
  }
};

WebServer::WebServer(const ListenAddress& listen, const std::string& document_root, OnPageText on_page_text)
    : on_page_text_(std::move(on_page_text)) {
  const std::string ports = listen.text();
  // Ping-pong keeps an idle page's connection open and finds a vanished one within the timeout.
  const char* options[] = {"listening_ports", ports.c_str(),
                           "document_root", document_root.c_str(),
                           "num_threads", "16",
                           "enable_directory_listing", "no",
                           "enable_websocket_ping_pong", "yes",
                           "websocket_timeout_ms", "1000",
                           nullptr};
  mg_callbacks callbacks{};
  mg_init_data init{&callbacks, this, options};
  char error_text[256] = "";
  mg_error_data error{nullptr, error_text, sizeof error_text};
  mg_init_library(0);
  ctx_ = mg_start2(&init, &error);
  if (ctx_ == nullptr) {
    mg_exit_library();
    throw std::runtime_error("cannot serve on " + ports + ": " + (error_text[0] != 0 ? error_text : "civetweb failed to start"));
  }
  mg_set_websocket_handler(ctx_, "/ws", &WebServer::onConnect, &WebServer::onReady, &WebServer::onData,
                           &WebServer::onClose, this);
  mg_server_port bound{};
  port_ = mg_get_server_ports(ctx_, 1, &bound) == 1 ? bound.port : listen.port;
}

WebServer::~WebServer() {
  mg_stop(ctx_);  // closes every page (onClose joins its sender)
  mg_exit_library();
}

void WebServer::publish(const std::string& frame) {
  std::lock_guard lock(mutex_);
  for (const auto& page : pages_) {
    std::lock_guard page_lock(page->mutex);
    if (page->full) ++page->skipped;
    page->mailbox = frame;
    page->full = true;
    page->wake.notify_one();
  }
}

int WebServer::pages() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(pages_.size());
}

std::int64_t WebServer::framesSkipped() const {
  std::lock_guard lock(mutex_);
  std::int64_t n = skipped_closed_;
  for (const auto& page : pages_) {
    std::lock_guard page_lock(page->mutex);
    n += page->skipped;
  }
  return n;
}

int WebServer::onConnect(const mg_connection*, void* self) {
  auto* server = static_cast<WebServer*>(self);
  std::lock_guard lock(server->mutex_);
  return static_cast<int>(server->pages_.size()) < kMaxPages ? 0 : 1;  // 1: refuse
}

void WebServer::onReady(mg_connection* conn, void* self) {
  auto* server = static_cast<WebServer*>(self);
  auto page = std::make_shared<Page>();
  page->conn = conn;
  page->sender = std::thread([p = page.get()] { p->send(); });
  std::lock_guard lock(server->mutex_);
  server->pages_.push_back(std::move(page));
}

int WebServer::onData(mg_connection*, int flags, char* data, std::size_t len, void* self) {
  const int opcode = flags & 0xf;
  if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
  if (opcode == MG_WEBSOCKET_OPCODE_TEXT) {
    auto* server = static_cast<WebServer*>(self);
    if (server->on_page_text_) server->on_page_text_(std::string(data, len));
  }
  return 1;  // keep the connection
}

void WebServer::onClose(const mg_connection* conn, void* self) {
  auto* server = static_cast<WebServer*>(self);
  std::shared_ptr<Page> page;
  {
    std::lock_guard lock(server->mutex_);
    const auto it = std::find_if(server->pages_.begin(), server->pages_.end(),
                                 [&](const auto& p) { return p->conn == conn; });
    if (it == server->pages_.end()) return;
    page = *it;
    server->pages_.erase(it);
    std::lock_guard page_lock(page->mutex);
    server->skipped_closed_ += page->skipped;
  }
  {
    std::lock_guard page_lock(page->mutex);
    page->closed = true;
  }
  page->wake.notify_one();
  page->sender.join();
}

}  // namespace cosmik::viz
