# graspga images: `server` (graspga-server, non-root, health-checked) and `client` (the graspga
# Python front with the viewer). Build from the repository root:
#   docker build -f docker/Dockerfile --target server -t graspga-server .
#   docker build -f docker/Dockerfile --target client -t graspga-client .
# The same scripts/install-deps.sh as the README and CI installs every dependency.

FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN /src/scripts/install-deps.sh build && rm -rf /var/lib/apt/lists/*
COPY . /src
WORKDIR /src
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DGRASPGA_BUILD_TESTS=OFF -DGRASPGA_BUILD_BENCHMARKS=OFF \
 && cmake --build /build --parallel \
 && pip wheel --no-build-isolation --no-index --no-deps /build/python -w /wheels
# The viewer: taken as built in the context (web/dist, made by scripts/build-web.sh) when there,
# else built here from the npm registry.
RUN if [ -f web/dist/index.html ]; then mkdir -p /build/web && cp -r web/dist/. /build/web/; \
    else scripts/build-web.sh /build/web; fi

FROM debian:bookworm AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN /tmp/install-deps.sh runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh \
 && useradd --system --uid 10001 --create-home --home-dir /var/lib/graspga graspga
COPY --from=build /build/share/graspga /usr/local/share/graspga
# Containers share no /dev/shm: UDPv4 only (docs/containers.md).
ENV GRASPGA_PROFILE=/usr/local/share/graspga/profiles/udp_only.xml
# malloc backs its big blocks (a 10^6-point goal's 48 MB buffers) with transparent huge pages
# where the kernel allows them (madvise): 2 MB page faults instead of 4 kB ones took a 10^6-point
# goal's submit-to-accepted over UDP from 516-630 to 99-124 ms (docs/performance.md, "Big
# objects"). A no-op where THP is off.
ENV GLIBC_TUNABLES=glibc.malloc.hugetlb=1

FROM runtime AS server
COPY --from=build /build/bin/graspga-server /usr/local/bin/graspga-server
USER graspga
HEALTHCHECK --interval=5s --timeout=3s --start-period=5s --retries=3 \
  CMD test $(( $(date +%s) - $(stat -c %Y /tmp/graspga-server.health) )) -lt 5
ENTRYPOINT ["/bin/sh", "-c", "exec graspga-server --profile \"$GRASPGA_PROFILE\" --health-file /tmp/graspga-server.health \"$@\"", "graspga-server"]

FROM runtime AS client
COPY --from=build /wheels /tmp/wheels
COPY --from=build /build/web /usr/local/share/graspga/web
RUN python3 -m venv --system-site-packages /opt/graspga \
 && /opt/graspga/bin/pip install --no-index --no-deps /tmp/wheels/*.whl \
 && rm -rf /tmp/wheels
ENV PATH=/opt/graspga/bin:$PATH \
    GRASPGA_WEB_ROOT=/usr/local/share/graspga/web \
    GRASPGA_DB=/var/lib/graspga/runs.sqlite
USER graspga
WORKDIR /var/lib/graspga
EXPOSE 8000
ENTRYPOINT ["/bin/sh", "-c", "exec graspga \"$@\"", "graspga"]
CMD ["serve", "--host", "0.0.0.0", "--port", "8000"]
