"""``python -m derivations [--json] [--fresh]``: print every verdict (from the result cache unless ``--fresh``)."""

from __future__ import annotations

import argparse
import json
import sys

from ._core import all_verdicts, cached_verdicts


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m derivations", description=__doc__)
    p.add_argument("--json", action="store_true", help="print the verdicts as a JSON list")
    p.add_argument("--fresh", action="store_true",
                   help="recompute every verdict instead of reading the cached ones (the cache is keyed by the code)")
    args = p.parse_args(argv)
    verdicts = all_verdicts() if args.fresh else cached_verdicts()
    if args.json:
        print(json.dumps([v.to_json() for v in verdicts], indent=2))
        return 0
    w = max([len(v.equation) for v in verdicts] + [8])
    print(f"{'equation':<{w}}  {'status':<10}  {'topic':<18}  detail")
    for v in verdicts:
        print(f"{v.equation:<{w}}  {v.status:<10}  {v.topic:<18}  {v.detail}")
    counts = {s: sum(v.status == s for v in verdicts) for s in sorted({v.status for v in verdicts})}
    print(f"\n{len(verdicts)} equations checked: " + ", ".join(f"{n} {s}" for s, n in counts.items()))
    return 1 if counts.get("mismatch") else 0


if __name__ == "__main__":
    sys.exit(main())
