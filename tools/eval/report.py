#!/usr/bin/env python3
"""Assembles docs/evaluation.md from tools/eval/evaluation.md.in and the tables the experiment
tools wrote into tools/eval/results/ ({{name.md}} is replaced by tools/eval/results/name.md; a missing table says so).

    python3 tools/eval/report.py
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    text = open(os.path.join(here, "evaluation.md.in")).read()

    def table(m):
        p = os.path.join(common.TABLES, m.group(1))
        if not os.path.exists(p):
            return f"*(not measured yet: run the command above to write tools/eval/results/{m.group(1)})*"
        return open(p).read().rstrip("\n")

    text = re.sub(r"\{\{([a-z0-9_]+\.md)\}\}", table, text)
    path = common.out("evaluation.md")
    with open(path, "w") as f:
        f.write(text)
    print(path)


if __name__ == "__main__":
    main()
