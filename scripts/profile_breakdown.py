#!/usr/bin/python3
"""Cost breakdown of a `perf record -e cpu-clock` profile by the inlined function
each sample lies in (the hot kernels are flattened into one symbol each, so the
symbol alone says little).  Needs a binary with debug information (-g).

usage: scripts/profile_breakdown.py perf.data BINARY [--top N]

Every sample's address is resolved with `addr2line -i` into its inline chain
(innermost first); a sample is counted under the first category whose pattern
matches a function or file of the chain, innermost first (see CATEGORIES).
"""
import collections
import re
import subprocess
import sys

# (category, regular expression on "function at file:line" of an inline frame), in order
CATEGORIES = [
    ("Bullet (drive train)", r"\bbt[A-Z]|machine/|coupling/|libBullet|libLinearMath"),
    ("output (HDF5, CSV, series)", r"io/|H5|hdf5|libhdf5|app/sensors|app/runner"),
    ("mesh: closest points", r"closest_point_on_triangle"),
    ("mesh: contact resolution", r"resolve_mesh_contacts|shared_feature_is_minimum|seam_feature|carry_patch_history|mesh_contact_detail"),
    ("walls: contact law and loads", r"wall_contact|wall_forces|touch_analytic"),
    ("lists: candidates near meshes", r"triangles_near"),
    ("lists: build", r"rebuild_lists|lists\.cpp|partition_threads|Particles::permute|find_in_row"),
    ("pairs: contact law", r"evaluate_pairs|at \S*dem/contact/"),
    ("pairs: candidates, gather, scatter", r"chunk_contacts"),
    ("integration (kick, drift)", r"kick_drift|chunk_finish"),
    ("sinks, inlets", r"remove_sinks|feed_inlets|insertion"),
    ("threads (team)", r"Team::|team\.cpp"),
]


def strip_templates(fn):
    """a function name without its template arguments and parameters"""
    out, depth = [], 0
    for ch in fn:
        if ch == "<":
            depth += 1
        elif ch == ">":
            depth = max(0, depth - 1)
        elif depth == 0:
            out.append(ch)
    return re.sub(r"\(.*", "", "".join(out))


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    data, binary = sys.argv[1], sys.argv[2]
    top = int(sys.argv[sys.argv.index("--top") + 1]) if "--top" in sys.argv else 25
    script = subprocess.run(["perf", "script", "-i", data, "-F", "ip,sym,dso", "--show-mmap-events"],
                            capture_output=True, text=True).stdout
    samples = collections.Counter()
    dsos = {}
    maps = []  # (start, length, pgoff) of the binary's mappings: runtime address -> file offset
    name = binary.split("/")[-1]
    for line in script.splitlines():
        if "PERF_RECORD_MMAP" in line:
            m = re.search(r"\[(0x[0-9a-f]+)\((0x[0-9a-f]+)\) @ (0x[0-9a-f]+|0) ", line)
            if m and line.rstrip().endswith(name):
                maps.append((int(m.group(1), 16), int(m.group(2), 16), int(m.group(3), 16)))
            continue
        parts = line.split()
        if not parts:
            continue
        ip = parts[0]
        dso = parts[-1].strip("()") if parts[-1].startswith("(") else ""
        samples[ip] += 1
        dsos[ip] = (dso, " ".join(parts[1:-1]))
    total = sum(samples.values())
    mine = set(ip for ip in samples if dsos[ip][0].endswith(name))
    addrs = {}
    # file offset -> virtual address of the binary's loadable segments
    segs = []
    for line in subprocess.run(["readelf", "-lW", binary], capture_output=True, text=True).stdout.splitlines():
        f = line.split()
        if f and f[0] == "LOAD":
            segs.append((int(f[1], 16), int(f[2], 16), int(f[4], 16)))  # offset, vaddr, filesz

    def vaddr(ip):
        a = int(ip, 16)
        for start, length, pgoff in maps:
            if start <= a < start + length:
                off = a - start + pgoff
                for o, v, n in segs:
                    if o <= off < o + n:
                        return off - o + v
        return a

    chains = {}
    if mine:
        addrs = {ip: vaddr(ip) for ip in mine}
        out = subprocess.run(["addr2line", "-f", "-i", "-C", "-a", "-e", binary] + [hex(addrs[ip]) for ip in mine],
                             capture_output=True, text=True).stdout
        cur = None
        lines = out.splitlines()
        k = 0
        while k < len(lines):
            if lines[k].startswith("0x"):
                cur = int(lines[k], 16)
                chains[cur] = []
                k += 1
                continue
            fn, loc = lines[k], lines[k + 1] if k + 1 < len(lines) else ""
            chains[cur].append(strip_templates(fn) + " at " + loc)
            k += 2
    by_cat = collections.Counter()
    by_fn = collections.Counter()
    for ip, n in samples.items():
        dso, sym = dsos[ip]
        chain = chains.get(addrs[ip], []) if ip in mine else [sym + " at " + dso]
        inner = chain[0] if chain else sym
        by_fn[inner.split(" at ")[0][:90]] += n
        cat = "other"
        for name, pat in CATEGORIES:
            if any(re.search(pat, f) for f in chain):
                cat = name
                break
        by_cat[cat] += n
    print(f"{total} samples\n")
    print("| part | share |\n|---|---:|")
    for cat, n in by_cat.most_common():
        print(f"| {cat} | {100.0 * n / total:.1f} % |")
    if "--lines" in sys.argv:
        by_line = collections.Counter()
        for ip, n in samples.items():
            if ip in mine and chains.get(addrs[ip]):
                # the innermost frame outside the small vector helpers and the standard library
                frames = [f for f in chains[addrs[ip]] if not re.search(r"vec3\.hpp|/usr/include/", f)] or chains[addrs[ip]]
                by_line[frames[0].split(" at ")[1].split(" (")[0].split("/dem/")[-1]] += n
        print("\nsource lines (innermost):")
        for ln, n in by_line.most_common(top):
            print(f"{100.0 * n / total:6.2f} %  {ln}")
    print(f"\ninnermost functions (top {top}):")
    for fn, n in by_fn.most_common(top):
        print(f"{100.0 * n / total:6.2f} %  {fn}")


if __name__ == "__main__":
    main()
