#pragma once
// Keeping freed memory in the heap (glibc malloc), for code that frees and allocates the same
// arrays over and over.
//
// With glibc's defaults the top of the heap is handed back to the system as soon as a few MB
// lie free there, and arrays above an adaptive threshold (at most 32 MB) are fresh mappings
// that are unmapped when freed. Either way the next array of that size page-faults all of its
// pages in again (the kernel zeroes each one; with two threads running, each unmap also costs
// a TLB shootdown). The default's steps free and allocate arrays of the same sizes many times
// (every round of the normal field, every chain of the low-pass bank, every block visit out
// of core), so its memory went back and forth on every step.
//
// Two policies, each held by a guard for as long as it is needed (the guard puts back the
// policy it found):
// - SmallArrays: arrays up to 16 MB come from the heap, and the heap is never trimmed; larger
//   arrays are mapped fresh as before, so the peak of a large mesh, whose arrays would
//   otherwise stay in the heap and fragment it, does not grow. 16 MB is a 48-byte-per-vertex
//   array of 350 000 vertices. The command-line programs hold it for their whole run (they
//   own the process). Measured (bench/README.md, "Speed and memory of the default"):
//   bunny00 0.2 whole process 0.65 -> 0.58 s, peak 34 MB either way; the 1M-vertex cube
//   12.6 s and 439.1 MB either way. Keeping every array instead was faster there too
//   (11.6 s) but raised the peak by 2.7 MB at 1M and 73 MB at 10M vertices (4 330 -> 4 403 MB).
// - AllArrays: no array is mapped fresh. A BlockStore holds it while blocks go to disk: they
//   are loaded and freed seven times per round, hundreds of MB each, and alike, so the heap
//   is reused (the 1M cube in 5 blocks: 115 -> 44 s, peak 284 -> 289 MB).
//
// Without any guard: glibc's static values (mmap above 128 KB, trim above 128 KB); glibc has
// no call that brings its adaptive threshold back.

namespace mrfmesh::util {

enum class HeapPolicy { Default, SmallArrays, AllArrays };

class KeepFreedMemory {
 public:
  explicit KeepFreedMemory(HeapPolicy policy);
  ~KeepFreedMemory();
  KeepFreedMemory(const KeepFreedMemory&) = delete;
  KeepFreedMemory& operator=(const KeepFreedMemory&) = delete;

 private:
  HeapPolicy previous_;
};

}  // namespace mrfmesh::util
