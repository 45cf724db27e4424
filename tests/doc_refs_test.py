#!/usr/bin/env python3
"""Every document a source file or a Markdown page cites exists in the repository.

    doc_refs_test.py ROOT            scan every text file under ROOT
    doc_refs_test.py ROOT FILE...    scan only these files (paths from ROOT)

Exit 0 when every reference resolves, 1 with one line per broken reference.

What counts as a reference to a document:
  - a Markdown link or image in a .md file, [text](target): the target must
    exist relative to the page (as GitHub resolves it); URLs and #anchors
    are not checked;
  - a path to a document named in capitals, anywhere: README.md,
    FIDELITY.md, docs/ARCHITECTURE.md. It must exist relative to ROOT or to
    the citing file's folder;
  - a bare document name followed by a quoted section, README "Section",
    when NAME.md is a document of the repository (ROOT, docs/, or the citing
    file's folder);
  - any mention of the old design document by its name in capitals (with or
    without .md). It never was in the repository; its content moved to
    docs/ARCHITECTURE.md, so a mention always fails.
A quoted section after a document, DOC.md "Section" or DOC.md, "Section"
(it may run over a comment's line break), must be the start of one of its
headings (case and backticks ignored). "DOC.md row 9" and "rows 14-18, 56"
must be rows of its table (a line starting with "| 9 |").

What is not checked, on purpose:
  - lowercase .md names (summary.md, DIR/summary.md): files a command writes;
  - files that live outside the repository: the paper (shared/paper/...),
    the authors' code (g-ch/hybrid_local_map). Write them as a URL, an
    absolute path, or a path under one of OUTSIDE below; only the design
    document is refused wherever it is named.
Not scanned: .git, build trees, results/ outputs (only results/README.md),
the fuzz corpus (tests/data/fuzz, random bytes), the probes of this test
(tests/data/doc_refs, scanned when named on the command line), and this file.
"""

import os
import re
import sys

OUTSIDE = ("shared/",)  # the folder beside the checkout that holds the paper
SKIP_DIRS = {".git", "__pycache__", "out"}
SKIP_PATHS = ("tests/data/fuzz", "tests/data/doc_refs")
OLD = "DESIGN"  # the design document that lived outside the repository

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
DOC_PATH = re.compile(r"(?<![\w/.-])((?:[\w.-]+/)*[A-Z][A-Z0-9_]*\.md)\b")
BARE = re.compile(r"\b([A-Z][A-Z0-9_]{2,})(?:'s)?[ \t]*,?[ \t]*(?=\")")
OLD_WORD = re.compile(r"\b" + OLD + r"\b")
# what follows a citation: an optional "'s" and comma, then the quoted section
SECTION = re.compile(r"^(?:'s)?\s*,?\s*\"([^\"\n]{1,160})\"")
ROWS = re.compile(r"^\s*,?\s*rows?\s+(\d+(?:\s*(?:-|,|and)\s*\d+)*)")
COMMENT_START = re.compile(r"\n[ \t]*(?://+!?|#+|\*+|--)?[ \t]*")


def is_text(path):
    try:
        with open(path, "rb") as f:
            return b"\0" not in f.read(8192)
    except OSError:
        return False


def files_under(root):
    for d, dirs, names in os.walk(root):
        rel_d = os.path.relpath(d, root)
        keep = []
        for x in sorted(dirs):
            rel = os.path.normpath(os.path.join(rel_d, x))
            if x in SKIP_DIRS or x == "build" or x.startswith("build-") or rel.startswith(SKIP_PATHS):
                continue
            if rel == "results":
                continue  # outputs; results/README.md is added below
            keep.append(x)
        dirs[:] = keep
        for n in sorted(names):
            yield os.path.normpath(os.path.join(rel_d, n))
    if os.path.exists(os.path.join(root, "results", "README.md")):
        yield "results/README.md"


def norm(text):
    return " ".join(text.replace("`", "").lower().split())


def headings(path):
    out = []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            m = re.match(r"^#{1,6}\s+(.*)", line)
            if m:
                out.append(norm(m.group(1)))
    return out


def rows(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return {m.group(1) for m in (re.match(r"^\|\s*(\d+)\s*\|", l) for l in f) if m}


def row_numbers(spec):
    nums = []
    for part in re.split(r"\s*(?:,|and)\s*", spec):
        if "-" in part:
            a, b = (int(x) for x in part.split("-"))
            nums += range(a, b + 1)
        elif part.strip():
            nums.append(int(part))
    return nums


def following(text, end):
    # the text after a citation, with comment markers at line starts removed
    return COMMENT_START.sub(" ", text[end:end + 400])


class Checker:
    def __init__(self, root):
        self.root = root
        self.errors = []

    def resolve(self, rel_file, target, from_page_only=False):
        here = os.path.dirname(rel_file)
        cands = [os.path.join(here, target)]
        if not from_page_only:
            cands += [target, os.path.join("docs", target)]
        for c in cands:
            if os.path.exists(os.path.join(self.root, c)):
                return os.path.normpath(c)
        return None

    def error(self, rel_file, text, pos, msg):
        line = text.count("\n", 0, pos) + 1
        self.errors.append(f"{rel_file}:{line}: {msg}")

    def check_after(self, rel_file, text, pos, end, doc):
        # the quoted section or the table rows a citation names
        if not doc.endswith(".md"):
            return
        rest = following(text, end)
        m = SECTION.match(rest)
        if m:
            want = norm(m.group(1))
            if not any(h.startswith(want) for h in headings(os.path.join(self.root, doc))):
                self.error(rel_file, text, pos, f'{doc} has no section "{m.group(1)}"')
        m = ROWS.match(rest)
        if m:
            have = rows(os.path.join(self.root, doc))
            for n in row_numbers(m.group(1)):
                if str(n) not in have:
                    self.error(rel_file, text, pos, f"{doc} has no row {n}")

    def scan(self, rel_file):
        path = os.path.join(self.root, rel_file)
        if not is_text(path) or os.path.getsize(path) > 2_000_000:
            return
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        for m in OLD_WORD.finditer(text):
            self.error(rel_file, text, m.start(),
                       f"cites {OLD}.md, which is not in the repository (its content is docs/ARCHITECTURE.md)")
        if rel_file.endswith(".md"):
            for m in LINK.finditer(text):
                target = m.group(1).split("#")[0]
                if not target or re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("/"):
                    continue
                found = self.resolve(rel_file, target, from_page_only=True)
                if found is None:
                    self.error(rel_file, text, m.start(), f"link to {target}, which does not exist")
        for m in DOC_PATH.finditer(text):
            target = m.group(1)
            if target.startswith(OUTSIDE) or OLD_WORD.search(target):
                continue
            found = self.resolve(rel_file, target)
            if found is None:
                self.error(rel_file, text, m.start(), f"cites {target}, which does not exist")
            else:
                self.check_after(rel_file, text, m.start(), m.end(), found)
        for m in BARE.finditer(text):
            name = m.group(1)
            if name == OLD:
                continue  # reported above
            found = self.resolve(rel_file, name + ".md")
            if found is not None:
                self.check_after(rel_file, text, m.start(), m.end(), found)


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    root = os.path.abspath(argv[1])
    me = os.path.relpath(os.path.abspath(__file__), root)
    files = argv[2:] or [f for f in files_under(root) if f != me]
    c = Checker(root)
    for f in files:
        c.scan(os.path.normpath(f))
    for e in c.errors:
        print(e)
    if c.errors:
        print(f"{len(c.errors)} broken document reference(s) in {len(files)} files")
        return 1
    print(f"every document reference resolves ({len(files)} files)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
