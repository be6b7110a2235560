# Debian bookworm image of the quadruped stack, built with the same scripts as CI.
#   docker build -f docker/Dockerfile -t quadruped .
#   docker run --rm -it quadruped                      # the simulated robot, headless
#   docker run --rm quadruped bash ci/test.sh          # every test
FROM debian:bookworm
ENV DEBIAN_FRONTEND=noninteractive LC_ALL=C.UTF-8
WORKDIR /ws
# Dependencies first (a layer that survives source edits).
COPY ci/ /ws/ci/
RUN bash ci/install_deps.sh && rm -rf /var/lib/apt/lists/*
COPY . /ws
RUN bash ci/build.sh
COPY docker/entrypoint.sh /entrypoint.sh
ENTRYPOINT ["/entrypoint.sh"]
CMD ["bash", "ci/run.sh"]
