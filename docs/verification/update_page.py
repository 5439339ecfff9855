#!/usr/bin/env python3
"""Copies one `spanrod verify` run into docs/verification.md.

The tables under "Results of one run" are the sections of verify.txt, and the
price table is built from verify.json (generated and reference kernels side by
side), so the page and the files beside it are always the same run. The prose
around the tables (and the "Regenerated on" paragraph) is edited by hand.
Not run by CI. Run from the repository root, after

    ./target/release/spanrod verify --json docs/verification/verify.json \
        --plots docs/verification > docs/verification/verify.txt

with `python3 docs/verification/update_page.py`.
"""

import json
import re

PAGE = "docs/verification.md"
TEXT = "docs/verification/verify.txt"
JSON = "docs/verification/verify.json"

# Page heading -> (verify.txt section, whether the block keeps the "==" line).
BLOCKS = {
    "### circle": ("circle", False),
    "### helix": ("helix", False),
    "### convergence (warm)": ("convergence", False),
    "### cantilever (warm and strategy)": ("cantilever", False),
    "### catenary": ("catenary", False),
    "### observed orders": ("observed order of the maximum position error, between successive meshes", True),
}


def sections(text):
    out, name, lines = {}, None, []
    for line in text.splitlines():
        m = re.match(r"^== (.*) ==$", line)
        if m:
            if name is not None:
                out[name] = lines
            name, lines = m.group(1), [line]
        elif name is not None:
            lines.append(line)
    if name is not None:
        out[name] = lines
    for k, v in out.items():
        while v and not v[-1].strip():
            v.pop()
        # Lines after the section that belong to the whole run (the "wrote
        # FILE" lines of the plots) are not part of a table.
        out[k] = [l for l in v if not l.startswith("wrote ")]
    return out


def replace_block(page, heading, body):
    i = page.index(heading + "\n")
    start = page.index("```\n", i) + 4
    end = page.index("```\n", start)
    return page[:start] + "\n".join(body) + "\n" + page[end:]


def price_table(runs, text_rows):
    price = [r for r in runs if r["study"] == "price"]
    if len(price) != len(text_rows):
        raise SystemExit(f"price: {len(price)} runs in JSON, {len(text_rows)} rows in text")
    labels = {}
    for r, row in zip(price, text_rows):
        labels[(r["case"], json.dumps(r["params"], sort_keys=True))] = row[:27].strip()
    pairs = {}
    for r in price:
        key = (r["case"], json.dumps(r["params"], sort_keys=True), r["scheme"], r["n"])
        pairs.setdefault(key, {})[r["kernels"]] = r
    lines = [
        "| case | scheme | n | max error (m) | generated: median time (s) | reference: median time (s) | reference / generated |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for (case, params, scheme, n), k in pairs.items():
        g, ref = k.get("generated"), k.get("reference")
        if g is None or ref is None:
            raise SystemExit(f"price: {case} {scheme} n = {n} lacks a kernel set")
        err = g["max_error_m"]
        err = f"{err:.3e}" if err is not None else "-"
        label = f"{case} {labels[(case, params)]}"
        lines.append(
            f"| {label} | {scheme} | {n} | {err} | {g['seconds']:.3e} | {ref['seconds']:.3e} | {ref['seconds'] / g['seconds']:.1f} |"
        )
    return lines


def main():
    page = open(PAGE).read()
    secs = sections(open(TEXT).read())
    for heading, (name, keep_heading) in BLOCKS.items():
        body = secs[name] if keep_heading else secs[name][1:]
        page = replace_block(page, heading, body)
    runs = json.load(open(JSON))["runs"]
    rows = [l for l in secs["price"][2:] if re.match(r"^\S.{26}\S", l) and not l.startswith("  ")]
    table = price_table(runs, rows)
    i = page.index("### price")
    start = page.index("| case |", i)
    end = page.index("\n\n", start)
    page = page[:start] + "\n".join(table) + page[end:]
    open(PAGE, "w").write(page)
    print(f"{PAGE}: {len(BLOCKS)} blocks and the price table ({len(table) - 2} rows) from {TEXT}, {JSON}")


if __name__ == "__main__":
    main()
