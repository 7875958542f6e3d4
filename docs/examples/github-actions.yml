# modelseg regression check for GitHub Actions: copy to .github/workflows/modelseg-check.yml.
# Builds on Debian 12 (scripts/setup.sh installs Debian's packages), runs `modelseg check` (the
# CI subset, benchmarks/ci.json, against the committed results/reference-ci), publishes the JUnit
# report, writes the Markdown summary to the job's page and keeps the results as an artifact.
# See docs/ci.md.
name: modelseg check

on:
  push:
  pull_request:

jobs:
  check:
    runs-on: ubuntu-latest
    container: debian:12
    env:
      CCACHE_DIR: ${{ github.workspace }}/.ccache
      CCACHE_BASEDIR: ${{ github.workspace }}
      MODELSEG_CACHE_DIR: ${{ github.workspace }}/.cache/modelseg
    steps:
      - name: Tools the checkout needs
        run: apt-get update -q && apt-get install -y -q --no-install-recommends git ca-certificates
      - uses: actions/checkout@v4
      - name: Trust the checkout (the container runs as another user than the workspace's owner)
        run: git config --global --add safe.directory "$GITHUB_WORKSPACE"
      - name: ccache
        uses: actions/cache@v4
        with:
          path: .ccache
          key: ccache-${{ runner.os }}-${{ github.sha }}
          restore-keys: ccache-${{ runner.os }}-
      - name: Model library (descriptor cache)
        uses: actions/cache@v4
        with:
          path: .cache/modelseg
          key: modelseg-library-${{ hashFiles('models/**', 'src/models/**', 'src/recognition/**') }}
          restore-keys: modelseg-library-
      - name: Install and build
        run: scripts/setup.sh
      - name: Regression check
        run: >
          build/modelseg check --config benchmarks/ci.json --baseline results/reference-ci
          --out results/check --junit results/check/junit.xml
          --markdown results/check/summary.md --json results/check/comparison.json
      - name: Summary on the job's page
        if: always()
        run: if [ -f results/check/summary.md ]; then cat results/check/summary.md >> "$GITHUB_STEP_SUMMARY"; fi
      - name: Publish the JUnit report
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: results/check/junit.xml
          check_name: modelseg regression check
      - name: Keep the results
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: modelseg-check-results
          path: results/check
          if-no-files-found: warn
