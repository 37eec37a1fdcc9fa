# SCOLE Lab service image: docker build -t scole-lab . && docker run -p 8080:8080 -v scole-data:/data scole-lab
# Build stages install exactly scripts/debian-packages.txt (the list scripts/setup.sh uses);
# the runtime stage installs only the packages that provide the libraries `scole` loads
# (scripts/runtime-packages.sh: e.g. libcpp-httplib0.11, libsqlite3-0, libmatio11 for the .mat export,
# libpq5 for a PostgreSQL job store: the same image runs `scole worker --db postgresql://...`).
# scripts/check-dockerfile.sh (run by CTest) checks these rules, since no Docker engine runs in CI.

# ---- build: compile `scole` ---------------------------------------------------------------
FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/list-packages.sh scripts/debian-packages.txt /tmp/pkgs/
RUN apt-get update \
 && sh /tmp/pkgs/list-packages.sh /tmp/pkgs/debian-packages.txt | xargs apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY CMakeLists.txt ./
COPY engine engine
COPY api api
COPY db db
COPY server server
COPY docs docs
COPY scripts scripts
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSCOLE_BUILD_TESTS=OFF -DSCOLE_BUILD_BENCH=OFF \
 && cmake --build build -j"$(nproc)" --target scole \
 && install -D build/server/scole /out/bin/scole \
 && sh scripts/runtime-packages.sh /out/bin/scole > /out/runtime-packages.txt \
 && cat /out/runtime-packages.txt

# ---- web: the dashboard with its vendored browser libraries (npm ci runs tools/vendor.mjs) --
FROM debian:bookworm AS web
ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update && apt-get install -y --no-install-recommends nodejs npm ca-certificates && rm -rf /var/lib/apt/lists/*
WORKDIR /src/web
COPY web/ ./
RUN npm ci --omit=dev --no-audit --no-fund && rm -rf node_modules

# ---- runtime --------------------------------------------------------------------------------
FROM debian:bookworm AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /out/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update \
 && xargs apt-get install -y --no-install-recommends < /tmp/runtime-packages.txt \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && useradd --system --uid 10001 --home-dir /app --shell /usr/sbin/nologin scole \
 && mkdir -p /data && chown scole:scole /data
COPY --from=build /out/bin/scole /usr/local/bin/scole
COPY --from=web /src/web /app/web
USER scole
WORKDIR /app
VOLUME ["/data"]
EXPOSE 8080
ENTRYPOINT ["/usr/local/bin/scole", "serve", "--host", "0.0.0.0", "--port", "8080", "--db", "/data/scole.db", "--web", "/app/web"]
