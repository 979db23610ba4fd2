# syntax=docker/dockerfile:1
# vertiplan daemon image: build on Debian 12 with the project's own
# dependency script and test entry point, run on bookworm-slim as uid 10001.
#   docker build -f deploy/docker/Dockerfile -t vertiplan:dev .
#   docker run --rm -p 127.0.0.1:8080:8080 vertiplan:dev

FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
# install-deps.sh uses sudo only when not root; the build stage is root.
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN /src/scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . /src
WORKDIR /src
# The same configure/build steps as scripts/run.sh (Release, no tests).
RUN cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DVERTIPLAN_BUILD_TESTS=OFF -DVERTIPLAN_BUILD_BENCH=OFF \
 && cmake --build build/release -j"$(nproc)" --target vertiplan vertiplan-cli \
 && install -D -m 0755 build/release/service/vertiplan /out/usr/local/bin/vertiplan \
 && install -D -m 0755 build/release/clients/cli/vertiplan-cli /out/usr/local/bin/vertiplan-cli \
 && install -D -m 0644 deploy/config/cyclonedds-loopback.xml /out/etc/vertiplan/cyclonedds.xml \
 && install -D -m 0644 deploy/docker/vertiplan.json /out/etc/vertiplan/vertiplan.json \
 && deploy/docker/runtime-packages.sh /out/usr/local/bin/vertiplan \
      /out/usr/local/bin/vertiplan-cli > /runtime-packages.txt

FROM debian:bookworm-slim AS runtime
ENV DEBIAN_FRONTEND=noninteractive
# Exactly the packages owning the binaries' shared libraries, as found by
# runtime-packages.sh in the build stage; curl serves the HEALTHCHECK only.
COPY --from=build /runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update -qq \
 && xargs -a /tmp/runtime-packages.txt apt-get install -y -qq --no-install-recommends \
      ca-certificates curl \
 && rm -rf /var/lib/apt/lists/* \
 && groupadd --system --gid 10001 vertiplan \
 && useradd --system --uid 10001 --gid 10001 --no-create-home \
      --home-dir /nonexistent --shell /usr/sbin/nologin vertiplan \
 && install -d -o 10001 -g 10001 -m 0750 /var/lib/vertiplan
COPY --from=build /out/ /
# Warm-start snapshot (warm_start_snapshot_path in vertiplan.json).
VOLUME ["/var/lib/vertiplan"]
USER 10001:10001
# Loopback/unicast-only DDS is mandatory; Kubernetes mounts its own file.
ENV CYCLONEDDS_URI=file:///etc/vertiplan/cyclonedds.xml
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=20s --retries=3 \
  CMD ["curl", "-fsS", "-o", "/dev/null", "http://127.0.0.1:8080/health/live"]
ENTRYPOINT ["/usr/local/bin/vertiplan"]
# 0.0.0.0 inside the container's own network namespace; publish the port on
# the host's 127.0.0.1 only (see docs/deploy.md).
CMD ["serve", "--config", "/etc/vertiplan/vertiplan.json", "--listen", "0.0.0.0:8080"]
