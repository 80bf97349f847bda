# The reference report as CI artifacts: HTML/PDF/JSON in out/, the checks and
# claims in the test tab (JUnit), a job summary and annotations, and a diff
# against the results attached to the last release (exit 1 on a regression).
# tests/test_github.py runs this job's steps locally, in order (a reduced report).
name: robocheck

on:
  push:
    branches: [main]
  pull_request:
  release:
    types: [published]
  workflow_dispatch:

permissions:
  contents: write   # a release gets its results attached (the next runs' baseline)
  checks: write     # the JUnit test report

jobs:
  report:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    env:
      OUT: out                         # make report writes here
      ROBOCHECK_JUNIT: out/junit.xml   # read by robocheck run/report as --junit
      BASELINE: baseline               # the last release's result JSON, for robocheck diff
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install
        run: make .venv/.installed-stamp
      # GITHUB_ACTIONS=true turns on --github: job summary and ::error/::warning annotations.
      # A failed check exits 1 and fails the job; the steps below still run.
      - name: Report
        id: report
        run: make report OUT="$OUT"
      - name: Upload out/
        if: ${{ !cancelled() }}
        uses: actions/upload-artifact@v4
        with:
          name: robocheck-out
          path: out/
          if-no-files-found: error
      - name: Checks and claims in the test tab
        if: ${{ !cancelled() }}
        uses: mikepenz/action-junit-report@v5
        with:
          report_paths: out/junit.xml
          check_name: robocheck
          include_passed: true
      - name: Baseline (the last release's results)
        if: ${{ !cancelled() && github.event_name != 'release' }}
        env:
          GH_TOKEN: ${{ github.token }}
        run: |
          if [ -d "$BASELINE" ]; then echo "baseline: $BASELINE is already there"; exit 0; fi
          tag=$(gh release view --json tagName --jq .tagName 2>/dev/null) \
            || { echo "no release yet: nothing to compare with"; exit 0; }
          mkdir -p "$RUNNER_TEMP/release"
          gh release download "$tag" --pattern robocheck-results.tar.gz --dir "$RUNNER_TEMP/release" \
            || { echo "release $tag has no robocheck-results.tar.gz: nothing to compare with"; exit 0; }
          mkdir -p "$BASELINE"
          tar -xzf "$RUNNER_TEMP/release/robocheck-results.tar.gz" -C "$BASELINE"
      - name: Diff against the baseline
        if: ${{ !cancelled() && github.event_name != 'release' }}
        run: |
          if [ ! -d "$BASELINE" ]; then echo "no baseline: diff skipped"; exit 0; fi
          .venv/bin/robocheck diff "$BASELINE" "$OUT"
      - name: Attach the results to the release
        if: ${{ github.event_name == 'release' }}
        env:
          GH_TOKEN: ${{ github.token }}
          TAG: ${{ github.event.release.tag_name }}
        run: |
          (cd "$OUT" && tar -czf "$RUNNER_TEMP/robocheck-results.tar.gz" ./*.json)
          gh release upload "$TAG" "$RUNNER_TEMP/robocheck-results.tar.gz" --clobber
