# graspga-server and the viewer, talking DDS over the compose network (UDPv4 only).
#   docker compose -f docker/compose.yaml up --build
# then open http://127.0.0.1:8000 ; plan from the host with
#   docker compose -f docker/compose.yaml run --rm viewer plan duck
#
# Profile `fleet`, for networks without multicast (docs/containers.md, "Discovery Server"): a Fast
# DDS Discovery Server, three servers and a viewer that discover each other only through it.
#   docker compose -f docker/compose.yaml --profile fleet up --build -d \
#     discovery fleet-1 fleet-2 fleet-3 fleet-viewer
# then open http://127.0.0.1:8001 ; plan with
#   docker compose -f docker/compose.yaml run --rm fleet-viewer plan duck
#
# Profile `secure` (docs/security.md): a server and a viewer with DDS-Security, each with its own
# identity from GRASPGA_PKI (default ../build/pki, as scripts/security/make-test-pki.sh makes it;
# its server/ and client/ directories readable by the images' user, uid 10001):
#   scripts/security/make-test-pki.sh build/pki && sudo chown -R 10001 build/pki/server build/pki/client
#   docker compose -f docker/compose.yaml --profile secure up --build -d secure-server secure-viewer
# then open http://127.0.0.1:8002 ; plan with
#   docker compose -f docker/compose.yaml run --rm secure-viewer plan duck
name: graspga

x-fleet-env: &fleet-env
  ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
  # Fast DDS 2.9 makes every participant created from its default discovery settings a client of
  # this Discovery Server (first in the list: server id 0); discovery needs no multicast.
  ROS_DISCOVERY_SERVER: discovery:11811

x-fleet-server: &fleet-server
  build: {context: .., dockerfile: docker/Dockerfile, target: server}
  image: graspga-server
  profiles: [fleet]
  environment: *fleet-env
  restart: unless-stopped
  depends_on: [discovery]

services:
  server:
    build: {context: .., dockerfile: docker/Dockerfile, target: server}
    image: graspga-server
    environment:
      ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
    restart: unless-stopped
  viewer:
    build: {context: .., dockerfile: docker/Dockerfile, target: client}
    image: graspga-client
    environment:
      ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
    command: ["serve", "--host", "0.0.0.0", "--port", "8000"]
    ports: ["127.0.0.1:${GRASPGA_PORT:-8000}:8000"]
    volumes: ["runs:/var/lib/graspga"]
    depends_on: [server]

  # The Discovery Server (Debian's fastdds-tools, in both images): `fastdds discovery -i 0 -l
  # 0.0.0.0 -p 11811` runs this program; started directly it gets SIGTERM from `compose stop`.
  discovery:
    build: {context: .., dockerfile: docker/Dockerfile, target: server}
    image: graspga-server
    profiles: [fleet]
    entrypoint: ["fast-discovery-server", "-i", "0", "-l", "0.0.0.0", "-p", "11811"]
    healthcheck: {disable: true}  # the image's check watches graspga-server's health file
    restart: unless-stopped
  fleet-1: *fleet-server
  fleet-2: *fleet-server
  fleet-3: *fleet-server
  fleet-viewer:
    build: {context: .., dockerfile: docker/Dockerfile, target: client}
    image: graspga-client
    profiles: [fleet]
    environment: *fleet-env
    command: ["serve", "--host", "0.0.0.0", "--port", "8000"]
    ports: ["127.0.0.1:${GRASPGA_FLEET_PORT:-8001}:8000"]
    volumes: ["fleet-runs:/var/lib/graspga"]
    depends_on: [fleet-1, fleet-2, fleet-3]

  secure-server:
    build: {context: .., dockerfile: docker/Dockerfile, target: server}
    image: graspga-server
    profiles: [secure]
    environment:
      ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
    command: ["--security", "/etc/graspga/security"]
    volumes: ["${GRASPGA_PKI:-../build/pki}/server:/etc/graspga/security:ro"]
    restart: unless-stopped
  secure-viewer:
    build: {context: .., dockerfile: docker/Dockerfile, target: client}
    image: graspga-client
    profiles: [secure]
    environment:
      ROS_DOMAIN_ID: ${ROS_DOMAIN_ID:-0}
      GRASPGA_SECURITY: /etc/graspga/security  # every graspga command's --security default
    command: ["serve", "--host", "0.0.0.0", "--port", "8000"]
    ports: ["127.0.0.1:${GRASPGA_SECURE_PORT:-8002}:8000"]
    volumes:
      - "${GRASPGA_PKI:-../build/pki}/client:/etc/graspga/security:ro"
      - "secure-runs:/var/lib/graspga"
    depends_on: [secure-server]
volumes:
  runs: {}
  fleet-runs: {}
  secure-runs: {}
