#pragma once

// Hands work to the file in the order it was submitted: top-level records, metadata and full
// chunks. In the background, a worker thread does the writing (compression included) and the
// submitting thread waits only while kMaxPendingChunks chunks are queued or being written;
// written chunks come back cleared to a pool, so that steady state allocates nothing.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "chunk_builder.hpp"
#include "mcap_output.hpp"
#include "mcap_records.hpp"

namespace cyclops::comms::viewer::mcap_detail {

class ChunkPipeline {
 public:
  static constexpr std::size_t kMaxPendingChunks = 4;

  ChunkPipeline(McapOutput& output, bool background, std::size_t chunk_reserve_bytes);
  ~ChunkPipeline();  // drains
  ChunkPipeline(const ChunkPipeline&) = delete;
  ChunkPipeline& operator=(const ChunkPipeline&) = delete;

  // An empty chunk: a written one, or a new one while the pool is empty.
  std::unique_ptr<ChunkBuilder> TakeEmptyChunk();
  void SubmitChunk(std::unique_ptr<ChunkBuilder> chunk);
  void SubmitRecords(Bytes records);
  void SubmitMetadata(Bytes record, std::string name);
  // Returns once everything submitted is written; the worker has stopped.
  void Drain();

 private:
  struct Job {
    std::unique_ptr<ChunkBuilder> chunk;  // or else:
    Bytes records;
    bool metadata = false;
    std::string metadata_name;
  };

  void Submit(Job job);
  void Run(Job& job);
  void WorkerLoop();

  McapOutput& output_;
  const std::size_t chunk_reserve_bytes_;
  std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable space_free_;
  std::deque<Job> queue_;
  std::size_t pending_chunks_ = 0;  // queued or being written
  std::vector<std::unique_ptr<ChunkBuilder>> pool_;
  bool stopping_ = false;
  std::thread worker_;  // last: it starts once everything it uses exists
};

}  // namespace cyclops::comms::viewer::mcap_detail
