#pragma once
// Keeping freed memory in the heap (glibc malloc), for code that frees and allocates large
// arrays over and over.
//
// With glibc's defaults an array above the mmap threshold is a fresh mapping: every use
// page-faults all of its pages in (the kernel zeroes each one) and its free unmaps them
// again, which with two threads running also costs a TLB shootdown. Below the threshold, the
// top of the heap is trimmed back to the system once 128 KB lie free there. The default's
// steps free and allocate arrays of the same sizes many times (every round of the normal
// field, every chain of the low-pass bank, every block visit out of core), so memory is
// handed back and faulted in again on every step. While a KeepFreedMemory exists, large
// arrays come from the heap and the heap is never trimmed: a freed array is reused by the
// next one.
//
// Measured (docs/defaults.md, "Speed"): bunny00 0.2 whole process 0.65 -> 0.56 s; the
// 1M-vertex cube in core 12.6 -> 11.4 s, peak RSS 439.2 -> 441.8 MB; out of core, the 1M cube
// in 5 blocks 115 -> 44 s, peak 284 -> 289 MB.
//
// Process-wide state: the command-line programs hold one for their whole run (they own the
// process), and a BlockStore holds one while blocks go to disk. glibc has no call that
// restores its adaptive mmap threshold, so the last guard's destruction sets the static
// defaults (mmap above 128 KB, trim above 128 KB).

namespace mrfmesh::util {

class KeepFreedMemory {
 public:
  KeepFreedMemory();
  ~KeepFreedMemory();
  KeepFreedMemory(const KeepFreedMemory&) = delete;
  KeepFreedMemory& operator=(const KeepFreedMemory&) = delete;
};

}  // namespace mrfmesh::util
