#pragma once
// StreamFifo<T>: a bounded FIFO between two SystemC threads (an IO stream and an engine, or two
// engines), sized like the chip's buffer in entries (rows, batches, ...). Entries are whole units
// of work, so a row costs one push and one pop: never one event per pixel (docs/architecture.md
// "Accelerator engines").
//
// - A producer that finds it full waits until a slot frees (back-pressure); a consumer that finds
//   it empty waits for data (starvation). Both may give up after a timeout (watchdogs).
// - Occupancy statistics (FifoOccupancy: level integral, maximum, full/empty cycles) and the
//   cycles producers and consumers spent waiting, in cycles of the FIFO's Clock.
// - Must be used from SC_THREADs (push/pop may wait); tryPush/tryPop never wait.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <systemc>
#include <utility>

#include "gleanmer/core/clock.h"
#include "gleanmer/core/fifo_occupancy.h"

namespace gleanmer::bus {

template <class T>
class StreamFifo {
 public:
  StreamFifo(std::string name, const Clock& clock, std::size_t capacity)
      : name_(std::move(name)), clock_(clock), occupancy_(capacity) {}
  StreamFifo(const StreamFifo&) = delete;
  StreamFifo& operator=(const StreamFifo&) = delete;

  const std::string& name() const { return name_; }
  const Clock& clock() const { return clock_; }
  std::size_t capacity() const { return occupancy_.capacity(); }
  std::size_t size() const { return queue_.size(); }
  bool empty() const { return queue_.empty(); }
  bool full() const { return queue_.size() >= occupancy_.capacity(); }
  const T& front() const { return queue_.front(); }

  // Waits while full, then appends.
  void push(T value) {
    const std::uint64_t t0 = now();
    while (full())
      sc_core::wait(read_event_);
    producer_stall_ += now() - t0;
    append(std::move(value));
  }
  // Like push, but gives up after `timeout` (returns false; value is left unchanged).
  bool push(T& value, const sc_core::sc_time& timeout) {
    const std::uint64_t t0 = now();
    const sc_core::sc_time deadline = sc_core::sc_time_stamp() + timeout;
    while (full()) {
      if (sc_core::sc_time_stamp() >= deadline) {
        producer_stall_ += now() - t0;
        return false;
      }
      sc_core::wait(deadline - sc_core::sc_time_stamp(), read_event_);
    }
    producer_stall_ += now() - t0;
    append(std::move(value));
    return true;
  }
  bool tryPush(T& value) {
    if (full()) return false;
    append(std::move(value));
    return true;
  }

  // Waits while empty, then removes the oldest entry.
  T pop() {
    const std::uint64_t t0 = now();
    while (empty())
      sc_core::wait(written_event_);
    consumer_stall_ += now() - t0;
    return take();
  }
  // Like pop, but gives up after `timeout` (returns false).
  bool pop(T& out, const sc_core::sc_time& timeout) {
    const std::uint64_t t0 = now();
    const sc_core::sc_time deadline = sc_core::sc_time_stamp() + timeout;
    while (empty()) {
      if (sc_core::sc_time_stamp() >= deadline) {
        consumer_stall_ += now() - t0;
        return false;
      }
      sc_core::wait(deadline - sc_core::sc_time_stamp(), written_event_);
    }
    consumer_stall_ += now() - t0;
    out = take();
    return true;
  }
  bool tryPop(T& out) {
    if (empty()) return false;
    out = take();
    return true;
  }

  // Drops every entry (an engine or stream reset); waiting producers are woken.
  void clear() {
    queue_.clear();
    occupancy_.clear(now());
    read_event_.notify(sc_core::SC_ZERO_TIME);
    if (observer_) observer_(0);
  }

  // Called after every level change with the new level (a device mirroring the level in a status
  // bit or an interrupt line).
  void setLevelObserver(std::function<void(std::size_t level)> observer) {
    observer_ = std::move(observer);
  }

  const FifoOccupancy& occupancy() const { return occupancy_; }
  std::uint64_t producerStallCycles() const { return producer_stall_; }
  std::uint64_t consumerStallCycles() const { return consumer_stall_; }
  // Notified (next delta) when an entry was added / removed.

 private:
  std::uint64_t now() const { return clock_.now(); }
  void append(T&& value) {
    queue_.push_back(std::move(value));
    occupancy_.push(now());
    written_event_.notify(sc_core::SC_ZERO_TIME);
    if (observer_) observer_(queue_.size());
  }
  T take() {
    T v = std::move(queue_.front());
    queue_.pop_front();
    occupancy_.pop(now());
    read_event_.notify(sc_core::SC_ZERO_TIME);
    if (observer_) observer_(queue_.size());
    return v;
  }

  std::string name_;
  const Clock& clock_;
  FifoOccupancy occupancy_;
  std::deque<T> queue_;
  sc_core::sc_event written_event_;
  sc_core::sc_event read_event_;
  std::uint64_t producer_stall_ = 0;
  std::uint64_t consumer_stall_ = 0;
  std::function<void(std::size_t)> observer_;
};

}  // namespace gleanmer::bus
