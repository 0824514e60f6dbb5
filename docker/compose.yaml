# graspga-server and the viewer, talking DDS over the compose network (UDPv4 only).
#   docker compose -f docker/compose.yaml up --build
# then open http://127.0.0.1:8000 ; plan from the host with
#   docker compose -f docker/compose.yaml run --rm viewer plan duck
name: graspga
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
volumes:
  runs: {}
