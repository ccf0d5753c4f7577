#!/usr/bin/env bash
# Remakes the pictures of docs/walkthrough.md by running the walk-through itself (spec/docs.md
# DOC-4): every picture is copied from the folder its block ran in, so the pictures are made by
# exactly the commands the text shows. Add --update to rewrite the quoted figures too.
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 scripts/doc_test.py --images "$@" docs/walkthrough.md
