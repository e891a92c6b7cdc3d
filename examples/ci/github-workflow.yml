# A GitHub Actions workflow for a bis plugin project: copy it to
# .github/workflows/bis.yml in your plugin's repository, next to a copy of
# check.sh, your experiment (with its scenarios) and the golden result
# check.sh --update wrote. It installs the bis Debian package, builds the
# plugin against it, sweeps the experiment and fails, printing the changed
# metrics, when the results differ from the golden one.
name: bis
on: [push, pull_request]
jobs:
  check:
    runs-on: ubuntu-latest
    # The package is built for Debian 12.
    container: debian:12
    env:
      # Where your project keeps the package (a release asset, an artifact
      # of your build of bis, or a copy in the repository).
      BIS_DEB_URL: https://example.org/bis_1.0.0_amd64.deb
    steps:
      - uses: actions/checkout@v4
      - name: Install bis and a compiler
        run: |
          apt-get update -qq
          apt-get install -y -qq --no-install-recommends ca-certificates curl cmake g++ make
          curl -fsSLo /tmp/bis.deb "$BIS_DEB_URL"
          apt-get install -y -qq --no-install-recommends /tmp/bis.deb
      - name: Build, sweep, diff against the golden result
        run: ci/check.sh . ci/ci.experiment ci/golden.binpb
