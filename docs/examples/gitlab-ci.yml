# modelseg regression check for GitLab CI: copy to .gitlab-ci.yml (or include it).
# Builds on Debian 12 (scripts/setup.sh installs Debian's packages), runs `modelseg check` (the
# CI subset, benchmarks/ci.json, against the committed results/reference-ci); the JUnit report
# shows in merge requests, the results folder (with the Markdown summary) is kept as an artifact.
# See docs/ci.md.
modelseg-check:
  image: debian:12
  variables:
    CCACHE_DIR: "$CI_PROJECT_DIR/.ccache"
    CCACHE_BASEDIR: "$CI_PROJECT_DIR"
    MODELSEG_CACHE_DIR: "$CI_PROJECT_DIR/.cache/modelseg"
  cache:
    - key: ccache
      paths:
        - .ccache
    - key:
        files:
          - models/models.json
          - src/recognition/model_library.cpp
        prefix: modelseg-library
      paths:
        - .cache/modelseg
  before_script:
    - apt-get update -q && apt-get install -y -q --no-install-recommends git ca-certificates
    - git config --global --add safe.directory "$CI_PROJECT_DIR"
    - scripts/setup.sh
  script:
    - >
      build/modelseg check --config benchmarks/ci.json --baseline results/reference-ci
      --out results/check --junit results/check/junit.xml
      --markdown results/check/summary.md --json results/check/comparison.json
  artifacts:
    when: always
    paths:
      - results/check
    reports:
      junit: results/check/junit.xml
