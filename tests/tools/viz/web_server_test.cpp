#include "tools/viz/web_server.hpp"

#include <arpa/inet.h>
#include <civetweb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include "tests/support/scratch_dir.hpp"

namespace cosmik::viz {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

/// A TCP connection to the server on 127.0.0.1.
int connectTo(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  return fd;
}

void sendAll(int fd, const std::string& text) { ASSERT_EQ(::send(fd, text.data(), text.size(), 0), static_cast<ssize_t>(text.size())); }

std::string receiveSome(int fd) {
  char buf[4096];
  const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
}

struct Page {
  std::atomic<int> frames{0};
  std::string newest;  ///< written by civetweb's client thread; read after it has closed
};

int onFrame(mg_connection*, int flags, char* data, std::size_t len, void* user) {
  if ((flags & 0xf) == MG_WEBSOCKET_OPCODE_TEXT) {
    auto* page = static_cast<Page*>(user);
    page->newest.assign(data, len);
    page->frames.fetch_add(1);
  }
  return 1;
}

class WebServerTest : public ::testing::Test {
 protected:
  void SetUp() override { std::ofstream(root_.path() / "index.html") << "<!doctype html><title>viz</title>\n"; }
  test::ScratchDir root_{"cosmik-web-server"};
};

TEST_F(WebServerTest, ServesThePageAndPushesFramesToEveryPage) {
  std::string received_text;
  WebServer server(ListenAddress{"127.0.0.1", 0}, root_.path().string(), [&](const std::string& t) { received_text = t; });
  ASSERT_GT(server.port(), 0);

  const int http = connectTo(server.port());
  sendAll(http, "GET /index.html HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
  const std::string reply = receiveSome(http);
  ::close(http);
  EXPECT_NE(reply.find("200 OK"), std::string::npos) << reply;

  Page page;
  char error[256] = "";
  mg_connection* ws = mg_connect_websocket_client("127.0.0.1", server.port(), 0, error, sizeof error, "/ws", nullptr,
                                                  &onFrame, nullptr, &page);
  ASSERT_NE(ws, nullptr) << error;
  for (int i = 0; i < 100 && server.pages() == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(server.pages(), 1);
  for (int i = 0; i < 3; ++i) {
    server.publish("{\"frame\":" + std::to_string(i) + "}");
    std::this_thread::sleep_for(50ms);
  }
  for (int i = 0; i < 100 && page.frames.load() < 3; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(page.frames.load(), 3);
  const std::string seek = R"({"seek_s": 2})";
  EXPECT_GT(mg_websocket_client_write(ws, MG_WEBSOCKET_OPCODE_TEXT, seek.data(), seek.size()), 0);
  for (int i = 0; i < 100 && received_text.empty(); ++i) std::this_thread::sleep_for(10ms);
  mg_close_connection(ws);
  EXPECT_EQ(page.newest, "{\"frame\":2}");
  EXPECT_EQ(received_text, seek);
}

TEST_F(WebServerTest, APageThatNeverReadsHoldsUpNeitherThePublisherNorTheOtherPages) {
  WebServer server(ListenAddress{"127.0.0.1", 0}, root_.path().string(), nullptr);
  // A page that opens the WebSocket and then reads nothing: its socket buffers fill up.
  const int stuck = connectTo(server.port());
  sendAll(stuck, "GET /ws HTTP/1.1\r\nHost: localhost\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                 "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
  Page page;
  char error[256] = "";
  mg_connection* ws = mg_connect_websocket_client("127.0.0.1", server.port(), 0, error, sizeof error, "/ws", nullptr,
                                                  &onFrame, nullptr, &page);
  ASSERT_NE(ws, nullptr) << error;
  for (int i = 0; i < 100 && server.pages() < 2; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(server.pages(), 2);

  // 200 frames of 256 kB (50 MB, far beyond the stuck socket's buffers) at 100 Hz.
  const std::string big(256 * 1024, 'x');
  Clock::duration slowest{};
  for (int i = 0; i < 200; ++i) {
    const auto t0 = Clock::now();
    server.publish(big);
    slowest = std::max(slowest, Clock::now() - t0);
    std::this_thread::sleep_for(10ms);
  }
  server.publish("{\"last\":true}");
  for (int i = 0; i < 300 && page.newest != "{\"last\":true}"; ++i) std::this_thread::sleep_for(10ms);
  mg_close_connection(ws);
  ::close(stuck);
  // publish() only fills mailboxes (it copies a frame per page): no wait on any socket.
  const double slowest_ms = std::chrono::duration<double, std::milli>(slowest).count();
  EXPECT_LT(slowest_ms, 20.0);
  EXPECT_EQ(page.newest, "{\"last\":true}");  // the reading page kept up to the end
  EXPECT_GT(page.frames.load(), 10);
  EXPECT_GT(server.framesSkipped(), 100);  // the stuck page got the newest frame at most, never a queue
}

}  // namespace
}  // namespace cosmik::viz
