name: ci

on:
  push:
  pull_request:

jobs:
  ci:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
        with:
          components: rustfmt, clippy
      - uses: Swatinem/rust-cache@v2
      - name: .ci/run
        run: bash .ci/run
        env:
          CI: "true"
      # The pictures of every change, to look at without building: all frames and GIFs
      # (out/ with its links resolved, which .ci/run copies into target/ci-artifact/out).
      - name: upload out/
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: out
          path: target/ci-artifact/out/
          if-no-files-found: warn
      # Diff images of a failed golden-frame test (expected | actual | changed).
      - name: upload golden diffs
        if: failure()
        uses: actions/upload-artifact@v4
        with:
          name: golden-diff
          path: tests/golden-diff/
          if-no-files-found: ignore
