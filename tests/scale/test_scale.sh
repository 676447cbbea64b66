#!/usr/bin/env bash
# The default in blocks (issue 16): `mrfmesh smooth` in core, out of core (--memory, blocks
# on disk), in blocks in memory (--blocks), and `mpirun -np 1/2/3 mrfmesh-mpi smooth` must
# write the same bytes, on a noisy fandisk and on a mesh with a boundary and two components;
# a rank with no block changes nothing; a killed rank ends the run with an error and no
# output; an unwritable scratch directory is named in the error. A binary PLY runs from the
# file (read and written by offsets) with the same bytes. Both models of the default run in
# blocks: fandisk keeps the normal field, the bumpy torus takes the low-pass.
#   test_scale.sh MRFMESH MRFMESH_MPI_OR_EMPTY FANDISK_OFF WORKDIR
set -uo pipefail
exe=$1 mpi=$2 fandisk=$3 work=$4
bench=$(cd "$(dirname "$0")/../../bench" && pwd)
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
same() { cmp -s "$1" "$2" || fail "$1 and $2 differ"; }
mpirun_() { mpirun --allow-run-as-root --oversubscribe "$@"; }

# Inputs: noisy fandisk; an open ridge and a closed sphere in one OFF file, noisy.
[ -f "$fandisk" ] || { echo "skip: $fandisk missing (libcgal-demo)"; exit 77; }
"$exe" noise "$fandisk" --sigma 0.2 --seed 3 -o fandisk.off -q || fail "noise"
"$exe" generate ridge --angle 60 -o ridge.off -q && "$exe" generate sphere -o sphere.off -q || fail "generate"
/usr/bin/python3 - <<'PY' || fail "two.off"
def read(path):
    t = open(path).read().split()
    nv, nf = int(t[1]), int(t[2])
    v = [t[4 + 3 * i:7 + 3 * i] for i in range(nv)]
    f, i = [], 4 + 3 * nv
    for _ in range(nf):
        k = int(t[i]); f.append([int(x) for x in t[i + 1:i + 1 + k]]); i += 1 + k
    return v, f
(va, fa), (vb, fb) = read("sphere.off"), read("ridge.off")
with open("two.off", "w") as out:
    out.write(f"OFF\n{len(va) + len(vb)} {len(fa) + len(fb)} 0\n")
    for p in va: out.write(" ".join(p) + "\n")
    for p in vb: out.write(f"{float(p[0]) + 40} {p[1]} {p[2]}\n")
    for f in fa: out.write("3 " + " ".join(map(str, f)) + "\n")
    for f in fb: out.write("3 " + " ".join(str(x + len(va)) for x in f) + "\n")
PY
"$exe" noise two.off --sigma 0.2 --seed 5 -o two_n.off -q || fail "noise two"

# A budget below what each mesh needs in core (550 bytes per vertex) and above what a run in
# blocks keeps of the whole mesh (150 bytes per vertex and a block), so that it runs in blocks.
declare -A budget=([fandisk]=2M [two_n]=1200K)
for m in fandisk two_n; do
  "$exe" smooth $m.off -o $m.core.ply --labels $m.core.csv -q || fail "$m in core"
  "$exe" smooth $m.off -o $m.disk.ply --labels $m.disk.csv --memory ${budget[$m]} --scratch "$work" 2> $m.disk.log ||
    fail "$m --memory: $(cat $m.disk.log)"
  grep -Eq "blocks? with" $m.disk.log || fail "$m --memory ${budget[$m]} did not run in blocks: $(cat $m.disk.log)"
  same $m.core.ply $m.disk.ply && same $m.core.csv $m.disk.csv
  [ -z "$(ls -d "$work"/mrfmesh-blocks-* 2>/dev/null)" ] || fail "the blocks' directory was left behind"
  "$exe" smooth $m.off -o $m.mem.ply --labels $m.mem.csv --blocks 7 -q || fail "$m --blocks"
  same $m.core.ply $m.mem.ply && same $m.core.csv $m.mem.csv
  "$exe" smooth $m.off -o $m.disk5.ply --labels $m.disk5.csv --blocks 5 --scratch "$work" -q || fail "$m --blocks 5 --scratch"
  same $m.core.ply $m.disk5.ply && same $m.core.csv $m.disk5.csv
  if [ -n "$mpi" ]; then
    for np in 1 2 3; do
      mpirun_ -np $np "$mpi" smooth $m.off -o $m.mpi$np.ply --labels $m.mpi$np.csv -q || fail "$m mpirun -np $np"
      same $m.core.ply $m.mpi$np.ply && same $m.core.csv $m.mpi$np.csv
    done
    # One block for three ranks: two of them hold none.
    mpirun_ -np 3 "$mpi" smooth $m.off -o $m.mpi1b.ply --blocks 1 -q || fail "$m one block on three ranks"
    same $m.core.ply $m.mpi1b.ply
  fi
  echo "ok: $m: in core, --memory ${budget[$m]} ($(grep -o '[0-9]* blocks* with [0-9]*-ring halos' $m.disk.log)), --blocks 7, --blocks 5 on disk${mpi:+, mpirun -np 1/2/3, one block on 3 ranks}: identical"
done

# Run from the file (a binary PLY read and written by offsets, blocks cut out of it): the same
# bytes as in core, in memory and on disk; a file it cannot run from is read into memory
# instead, with a note saying why, and still gives the same bytes. two_n's sphere is in a
# scattered order (which a run from the file does not change): its copy in breadth-first order
# runs from the file.
/usr/bin/python3 - <<'PY' || fail "two_bfs.off"
t = open("two_n.off").read().split()
nv, nf = int(t[1]), int(t[2])
v = [t[4 + 3 * i:7 + 3 * i] for i in range(nv)]
f = [[int(x) for x in t[4 + 3 * nv + 4 * i + 1:4 + 3 * nv + 4 * i + 4]] for i in range(nf)]
around = [set() for _ in range(nv)]
for a, b, c in f: around[a] |= {b, c}; around[b] |= {a, c}; around[c] |= {a, b}
order, seen = [], [False] * nv
for root in range(nv):
    if seen[root]: continue
    seen[root] = True; order.append(root); head = len(order) - 1
    while head < len(order):
        for u in sorted(around[order[head]]):
            if not seen[u]: seen[u] = True; order.append(u)
        head += 1
rank = [0] * nv
for i, old in enumerate(order): rank[old] = i
with open("two_bfs.off", "w") as out:
    out.write(f"OFF\n{nv} {nf} 0\n")
    for old in order: out.write(" ".join(v[old]) + "\n")
    for g in f: out.write("3 " + " ".join(str(rank[x]) for x in g) + "\n")
PY
budget[two_bfs]=${budget[two_n]}
for m in fandisk two_bfs; do
  "$exe" convert $m.off -o $m.bin.ply -q || fail "convert $m"
  "$exe" smooth $m.bin.ply -o $m.fcore.ply -q || fail "$m.bin.ply in core"
  [ $m = fandisk ] && same $m.core.ply $m.fcore.ply  # the conversion to PLY keeps every bit
  "$exe" smooth $m.bin.ply -o $m.fdisk.ply --memory ${budget[$m]} --scratch "$work" 2> $m.fdisk.log || fail "$m from the file: $(cat $m.fdisk.log)"
  grep -q "cut from the file" $m.fdisk.log || fail "$m --memory did not run from the file: $(cat $m.fdisk.log)"
  same $m.fcore.ply $m.fdisk.ply
  "$exe" smooth $m.bin.ply -o $m.fmem.ply --blocks 5 2> $m.fmem.log || fail "$m --blocks 5 from the file"
  grep -q "5 blocks with .* cut from the file" $m.fmem.log || fail "$m --blocks 5 did not run from the file: $(cat $m.fmem.log)"
  same $m.fcore.ply $m.fmem.ply
  [ -z "$(ls -d "$work"/mrfmesh-blocks-* 2>/dev/null)" ] || fail "the blocks' directory was left behind"
  if [ -n "$mpi" ]; then
    for np in 1 2 3; do
      mpirun_ -np $np "$mpi" smooth $m.bin.ply -o $m.fmpi$np.ply 2> $m.fmpi$np.log || fail "$m mpirun -np $np from the file"
      grep -q "cut from the file" $m.fmpi$np.log || fail "$m mpirun -np $np did not run from the file: $(cat $m.fmpi$np.log)"
      same $m.fcore.ply $m.fmpi$np.ply
    done
    # Each rank's blocks on disk: the halo rows of a rank's own blocks go through files, the
    # others' through the exchange.
    mpirun_ -np 2 "$mpi" smooth $m.bin.ply -o $m.fmpid.ply --blocks 5 --scratch "$work" -q || fail "$m mpirun -np 2 --scratch"
    same $m.fcore.ply $m.fmpid.ply
    [ -z "$(ls -d "$work"/mrfmesh-blocks-* 2>/dev/null)" ] || fail "a rank's blocks' directory was left behind"
  fi
done
echo "ok: from the file: fandisk and two_bfs with --memory, --blocks 5${mpi:+, mpirun -np 1/2/3 and -np 2 with --scratch}: identical to in core"

# The smooth model in blocks (block/blocked_low_pass.h): a noisy bumpy torus of 50 000
# vertices, which the default smooths with the low-pass. 8 blocks with their 82-ring halos
# cut it; on disk, from the file, and over 2 and 3 ranks the bytes are the in-core ones.
/usr/bin/python3 "$bench/organic.py" torus.ply --vertices 50000 > /dev/null || fail "torus.ply"
"$exe" smooth torus.ply -o torus.core.ply 2> torus.core.log || fail "torus in core"
grep -q "low-pass (normal field moved" torus.core.log || fail "the torus did not take the low-pass: $(cat torus.core.log)"
"$exe" smooth torus.ply -o torus.b8.ply --blocks 8 2> torus.b8.log || fail "torus --blocks 8: $(cat torus.b8.log)"
grep -q "8 blocks with .* cut from the file.*low-pass in [0-9]* batches" torus.b8.log || fail "torus --blocks 8: $(cat torus.b8.log)"
same torus.core.ply torus.b8.ply
"$exe" smooth torus.ply -o torus.disk.ply --blocks 4 --scratch "$work" -q || fail "torus --blocks 4 --scratch"
same torus.core.ply torus.disk.ply
[ -z "$(ls -d "$work"/mrfmesh-blocks-* 2>/dev/null)" ] || fail "the blocks' directory was left behind"
if [ -n "$mpi" ]; then
  for np in 2 3; do
    mpirun_ -np $np "$mpi" smooth torus.ply -o torus.mpi$np.ply --blocks 6 -q || fail "torus mpirun -np $np"
    same torus.core.ply torus.mpi$np.ply
  done
  mpirun_ -np 3 "$mpi" smooth torus.ply -o torus.mpi1b.ply --blocks 1 -q || fail "torus: one block on three ranks"
  same torus.core.ply torus.mpi1b.ply
  mpirun_ -np 2 "$mpi" smooth torus.ply -o torus.mpid.ply --blocks 6 --scratch "$work" -q || fail "torus mpirun -np 2 --scratch"
  same torus.core.ply torus.mpid.ply
fi
echo "ok: the low-pass in blocks: torus --blocks 8 ($(grep -o '[0-9.]* vertices per vertex' torus.b8.log)), --blocks 4 on disk${mpi:+, mpirun -np 2/3 in 6 blocks, one block on 3 ranks}: identical to in core"
# Impulsive noise (step 0 of the default, src/mesh/outliers.h): fandisk with noise 0.05 and
# every 20th vertex thrown 1 mean edge length along its normal. The outliers found, their
# passes and the replaced positions are the in-core ones in blocks in memory, on disk, from
# the file and over 2 and 3 ranks.
"$exe" noise "$fandisk" --sigma 0.05 --seed 9 -o spiky.off -q || fail "noise spiky"
/usr/bin/python3 - <<'PY' || fail "spiky.off"
t = open("spiky.off").read().split()
nv, nf = int(t[1]), int(t[2])
v = [[float(x) for x in t[4 + 3 * i:7 + 3 * i]] for i in range(nv)]
f = [[int(x) for x in t[4 + 3 * nv + 4 * i + 1:4 + 3 * nv + 4 * i + 4]] for i in range(nf)]
sub = lambda a, b: [a[k] - b[k] for k in range(3)]
cross = lambda a, b: [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
n = [[0.0] * 3 for _ in range(nv)]
edges, total = 0, 0.0
for a, b, c in f:
    w = cross(sub(v[b], v[a]), sub(v[c], v[a]))
    for x in (a, b, c): n[x] = [n[x][k] + w[k] for k in range(3)]
    for p, q in ((a, b), (b, c), (c, a)): total += sum(d * d for d in sub(v[p], v[q])) ** 0.5; edges += 1
l = total / edges
for i in range(0, nv, 20):
    s = sum(d * d for d in n[i]) ** 0.5
    sign = 1 if (i // 20) % 2 else -1
    v[i] = [v[i][k] + sign * l * n[i][k] / s for k in range(3)]
with open("spiky.off", "w") as out:
    out.write(f"OFF\n{nv} {nf} 0\n")
    for p in v: out.write(" ".join(repr(x) for x in p) + "\n")
    for g in f: out.write("3 " + " ".join(map(str, g)) + "\n")
PY
"$exe" convert spiky.off -o spiky.bin.ply -q || fail "convert spiky"
"$exe" smooth spiky.off -o spiky.core.ply 2> spiky.core.log || fail "spiky in core"
grep -Eq "\([0-9]+ outliers moved" spiky.core.log || fail "no outliers found on spiky: $(cat spiky.core.log)"
for args in "--blocks 5" "--memory 2M --scratch $work"; do
  "$exe" smooth spiky.off -o spiky.b.ply $args -q || fail "spiky $args"
  same spiky.core.ply spiky.b.ply
  "$exe" smooth spiky.bin.ply -o spiky.f.ply $args 2> spiky.f.log || fail "spiky.bin.ply $args"
  grep -q "cut from the file" spiky.f.log || fail "spiky $args did not run from the file: $(cat spiky.f.log)"
  same spiky.core.ply spiky.f.ply
done
if [ -n "$mpi" ]; then
  for np in 2 3; do
    mpirun_ -np $np "$mpi" smooth spiky.off -o spiky.mpi$np.ply -q || fail "spiky mpirun -np $np"
    same spiky.core.ply spiky.mpi$np.ply
    mpirun_ -np $np "$mpi" smooth spiky.bin.ply -o spiky.fmpi$np.ply -q || fail "spiky mpirun -np $np from the file"
    same spiky.core.ply spiky.fmpi$np.ply
  done
fi
echo "ok: impulsive noise: $(grep -Eo '[0-9]+ outliers moved' spiky.core.log) on spiky fandisk; --blocks 5, --memory 2M${mpi:+, mpirun -np 2/3}, in memory and from the file: identical to in core"

/usr/bin/python3 - <<'PY' || fail "odd PLY files"
import struct
def ply(path, verts, faces, extra=b""):
    head = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(verts)}\nproperty double x\nproperty double y\n"
            f"property double z\nelement face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n").encode()
    with open(path, "wb") as out:
        out.write(head)
        for v in verts: out.write(struct.pack("<3d", *v))
        for f in faces: out.write(struct.pack("<B", len(f)) + struct.pack(f"<{len(f)}i", *f))
def read(path):
    t = open(path).read().split()
    nv, nf = int(t[1]), int(t[2])
    v = [tuple(map(float, t[4 + 3 * i:7 + 3 * i])) for i in range(nv)]
    f, i = [], 4 + 3 * nv
    for _ in range(nf):
        k = int(t[i]); f.append([int(x) for x in t[i + 1:i + 1 + k]]); i += 1 + k
    return v, f
v, f = read("fandisk.off")
ply("unused.ply", v + [(0.0, 0.0, 0.0)], f)                      # a vertex no face uses: read_mesh removes it
ply("flipped.ply", v, [f[0][::-1]] + f[1:])                      # one face the other way round: read_mesh reorients it
import random
perm = list(range(len(v))); random.Random(1).shuffle(perm)       # scattered order: breadth-first would halve the spans
inv = [0] * len(v)
for new, old in enumerate(perm): inv[old] = new
ply("shuffled.ply", [v[old] for old in perm], [[inv[x] for x in g] for g in f])
ply("nan.ply", [(float("nan"), 0.0, 0.0)] + v[1:], f)            # refused by both readers
ply("range.ply", v, f[:-1] + [[f[-1][0], f[-1][1], len(v) + 5]])   # a corner out of range, in the last rank's faces
a, b, c = f[-1]                                                  # a polygon: the last face and its neighbour
g = next(i for i, t in enumerate(f[:-1]) if any((t[k], t[(k + 1) % 3]) == (b, a) for k in range(3)))  # across (a, b)
d = next(x for x in f[g] if x not in (a, b))
ply("quad.ply", v, [t for i, t in enumerate(f[:-1]) if i != g] + [[a, d, b, c]])  # as one quad: read_mesh triangulates it
PY
for m in unused flipped shuffled; do
  "$exe" smooth $m.ply -o $m.core.ply -q || fail "$m in core"
  "$exe" smooth $m.ply -o $m.blk.ply --blocks 3 2> $m.log || fail "$m --blocks 3: $(cat $m.log)"
  grep -q "note: .*reading the mesh into memory instead" $m.log || fail "$m: no note that it was read into memory: $(cat $m.log)"
  same $m.core.ply $m.blk.ply
  echo "ok: $m.ply: $(grep -o 'note: [^;]*' $m.log | cut -c1-150)"
done
out=$("$exe" smooth fandisk.bin.ply -o small.ply --memory 100K 2>&1) && fail "no error for --memory 100K from the file"
grep -q "give at least" <<<"$out" || fail "unclear error for a small --memory from the file: $out"
[ ! -e small.ply ] || fail "output written despite the error"
out=$("$exe" smooth nan.ply -o nan.out.ply --blocks 3 2>&1) && fail "a NaN coordinate accepted from the file"
grep -q "vertex 0 has a NaN" <<<"$out" || fail "unclear error for a NaN coordinate: $out"
[ ! -e nan.out.ply ] || fail "output written despite the error"
# Under MPI each rank reads only its share of the file (src/block/rank_share.h): a fault one
# rank reads stops all of them with the message one process gives, and a file the run from
# the file cannot take is read into memory by every rank alike.
if [ -n "$mpi" ]; then
  for m in unused flipped shuffled; do
    mpirun_ -np 2 "$mpi" smooth $m.ply -o $m.mpi2.ply 2> $m.mpi.log || fail "$m mpirun -np 2: $(cat $m.mpi.log)"
    grep -q "note: .*reading the mesh into memory instead" $m.mpi.log || fail "$m mpirun -np 2: no note: $(cat $m.mpi.log)"
    same $m.core.ply $m.mpi2.ply
  done
  for m in nan range; do
    one=$("$exe" smooth $m.ply -o $m.one.ply --blocks 3 2>&1) && fail "$m.ply accepted from the file"
    out=$(mpirun_ -np 3 "$mpi" smooth $m.ply -o $m.mpi.ply 2>&1) && fail "$m.ply accepted by mpirun -np 3"
    grep -qF "$(grep -o 'error: .*' <<<"$one" | head -1)" <<<"$out" || fail "$m.ply: mpirun's error is not one process's: $out / $one"
    [ ! -e $m.mpi.ply ] || fail "$m.ply: output written despite the error"
  done
  mpirun_ -np 3 "$mpi" smooth quad.ply -o quad.mpi.ply 2> quad.mpi.log || fail "quad.ply mpirun -np 3: $(cat quad.mpi.log)"
  grep -q "note: .*has 4 corners.*reading the mesh into memory instead" quad.mpi.log || fail "quad.ply: no note: $(cat quad.mpi.log)"
  mpirun_ -np 1 "$mpi" smooth quad.ply -o quad.mpi1.ply -q || fail "quad.ply mpirun -np 1"
  mpirun_ -np 2 "$mpi" smooth fandisk.off -o off.mpi2.ply 2> off.mpi.log || fail "fandisk.off mpirun -np 2"
  grep -q "note: fandisk.off is not a PLY: every rank reads the whole mesh" off.mpi.log || fail "no note that every rank reads an OFF whole: $(cat off.mpi.log)"
  same quad.mpi1.ply quad.mpi.ply
  echo "ok: mpirun from the file: unused, flipped, shuffled read into memory alike; a NaN and a corner out of range refused as by one process; a polygon read into memory"
fi

# Sizes that are not sizes, and options the default does not take with blocks: usage errors.
for bad in abc 2X 0 -1 1.5G 99999999999T "" 2GG; do
  "$exe" smooth fandisk.off -o bad.ply --memory "$bad" -q 2> bad.log
  rc=$?
  [ $rc -eq 2 ] || fail "--memory '$bad': exit $rc, expected 2"
  grep -q "memory" bad.log || fail "--memory '$bad': the error does not name the option: $(cat bad.log)"
done
"$exe" smooth fandisk.off -o bad.ply --blocks 3 --method low-pass -q 2> bad.log && fail "--blocks with --method low-pass accepted"
grep -q "apply to --method auto" bad.log || fail "unclear error for --blocks with low-pass: $(cat bad.log)"
"$exe" smooth fandisk.off -o bad.ply --scratch . -q 2> bad.log && fail "--scratch alone accepted"
[ ! -e bad.ply ] || fail "output written despite a usage error"

# More blocks than memory can hold with their halos (each the whole mesh here), all kept in
# memory: refused before any block is cut, naming --blocks and --scratch.
"$exe" smooth fandisk.off -o many.ply --blocks 100000 -q 2> many.log
rc=$?
[ $rc -eq 2 ] || fail "--blocks 100000 in memory: exit $rc, expected 2: $(cat many.log)"
grep -q -- "--blocks 100000: .*--scratch" many.log || fail "unclear error for --blocks 100000: $(cat many.log)"
[ ! -e many.ply ] || fail "output written despite the error"

# A budget below the whole-mesh arrays of a run in blocks: refused, naming what it needs.
out=$("$exe" smooth fandisk.off -o small.ply --memory 100K 2>&1) && fail "no error for --memory 100K"
grep -q "give at least" <<<"$out" || fail "unclear error for a small --memory: $out"
[ ! -e small.ply ] || fail "output written despite the error"

# An unwritable scratch directory: a clear error naming it, no output.
out=$("$exe" smooth fandisk.off -o bad.ply --memory 2M --scratch /nonexistent/scratch 2>&1) && fail "no error for a bad --scratch"
grep -q "/nonexistent/scratch" <<<"$out" || fail "the error does not name the directory: $out"
[ ! -e bad.ply ] || fail "output written despite the error"

if [ -n "$mpi" ]; then
  # A rank killed in the middle of the run: mpirun reports it and exits non-zero, and no
  # output is left (rank 0 writes only at the end, atomically).
  "$exe" generate cube --n 200 -o big.ply -q && "$exe" noise big.ply --sigma 0.2 -o big_n.ply -q || fail "big input"
  mpirun_ -np 2 "$mpi" smooth big_n.ply -o killed.ply -q > kill.log 2>&1 &
  launcher=$!
  for _ in $(seq 600); do  # up to a minute: a loaded machine starts the ranks slowly
    pids=$(pgrep -f "mrfmesh-mpi smooth big_n.ply" | grep -v "^$launcher$")
    [ "$(wc -w <<<"$pids")" -ge 2 ] && break
    sleep 0.1
  done
  sleep 1
  victim=$(pgrep -f "mrfmesh-mpi smooth big_n.ply -o killed.ply" | sort -n | tail -1)
  kill -9 "$victim" 2>/dev/null || fail "no rank to kill"
  wait $launcher && fail "mpirun exited 0 after a rank was killed"
  [ ! -e killed.ply ] || fail "a killed run left an output"
  ls .killed.ply.tmp* 2>/dev/null && fail "a killed run left a temporary file"
  echo "ok: a killed rank ends the run with an error and no output: $(grep -m1 -i 'signal\|killed\|abort' kill.log)"

  # The ranks write their own rows of the result (block/write_parts.h). On a disk that holds
  # rank 0's part (header, faces, its rows: about 9 MB here) but not rank 1's, every rank
  # fails with the disk's error and nothing is left. Needs a small tmpfs (root).
  mkdir -p full
  if mount -t tmpfs -o size=10M tmpfs full 2>/dev/null; then
    mpirun_ -np 2 "$mpi" smooth big_n.ply -o full/out.ply -q > full.log 2>&1 && { umount full; fail "a full disk went unnoticed"; }
    grep -q "full/out.ply: write failed: No space left on device" full.log || { umount full; fail "unclear error for a full disk: $(head -3 full.log)"; }
    left=$(ls -A full)
    umount full
    [ -z "$left" ] || fail "a failed write in parts left files: $left"
    echo "ok: a rank that cannot write its part: $(grep -m1 'error:' full.log)"
  else
    echo "skip: no small tmpfs for the full-disk case (needs root)"
  fi
fi
echo "all scale tests passed"
