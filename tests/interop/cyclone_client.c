// A graspga client written against Cyclone DDS's C API, for interoperability tests with the
// Fast DDS server: it uses only the wire contract (idl/*.idl, docs/dds-contract.md), so it
// checks that a foreign DDS vendor can plan, be rejected, cancel and send 48 MB goals.
//
//   graspga-cyclone-client MODE [--domain N] [--action-name NAME] [--runs N] [--points N]
//                               [--timeout S] [--max-gap S]
//
// MODE: plan (N runs of a 400-point sphere, prints acceptance-to-result latency figures),
// rejected (population 1), cancel (a long goal canceled once executing), large (a 10^6-point
// sphere with a small search). Exits 0 on success, 1 naming the failure, 2 on bad usage.
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "graspga.h"

// ROS 2 action status codes (action_msgs/msg/GoalStatus).
enum { kStatusExecuting = 2, kStatusSucceeded = 4, kStatusCanceled = 5 };

typedef struct unique_identifier_msgs_msg_dds__UUID_ Uuid;
typedef graspga_interfaces_action_dds__PlanGrasps_SendGoal_Request_ GoalRequest;
typedef graspga_interfaces_action_dds__PlanGrasps_ResultMessage_ ResultMessage;
typedef graspga_interfaces_msg_dds__GoalEvent_ GoalEvent;
typedef graspga_interfaces_msg_dds__CancelRequest_ CancelRequest;
typedef graspga_interfaces_msg_dds__CancelReply_ CancelReply;
typedef graspga_interfaces_msg_dds__ServerState_ ServerState;
typedef action_msgs_msg_dds__GoalStatusArray_ GoalStatusArray;

typedef struct {
  int domain;
  const char* action;
  const char* mode;
  int runs;
  long points;       // 0: the mode's default
  double timeout_s;  // every wait; 0: the mode's default
  double max_gap_s;  // fail if a wait on the wire (see check_gap) exceeds it; 0: no check
  int servers;       // wait for this many servers (docs/dds-contract.md, "Delivery")
  bool first_match;  // send right after the goal writer's first match (the race servers cover)
  const char* points_out;  // write the goals' points here (x y z nx ny nz) for graspga-offline
  int generations;         // mode goals: generations of each goal
} Options;

// A reader with the waitset that blocks until it holds samples.
typedef struct {
  dds_entity_t reader;
  dds_entity_t waitset;
} Input;

typedef struct {
  dds_entity_t participant;
  dds_entity_t goal_writer;
  dds_entity_t cancel_writer;
  Input events;
  Input results;
  Input replies;
  Input servers;
  Input status;
  double timeout_s;
} Client;

static void fail(const char* format, ...) {
  va_list args;
  va_start(args, format);
  fputs("graspga-cyclone-client: FAILED: ", stderr);
  vfprintf(stderr, format, args);
  fputc('\n', stderr);
  va_end(args);
  // Leave the domain cleanly: else the server keeps our readers matched until the lease ends
  // and waits for their acknowledgements when it shuts down.
  dds_delete(DDS_CYCLONEDDS_HANDLE);
  exit(1);
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_s(double seconds) {
  if (seconds <= 0) return;
  struct timespec ts = {(time_t)seconds, (long)((seconds - (double)(time_t)seconds) * 1e9)};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}

static void check(dds_return_t rc, const char* what) {
  if (rc < 0) fail("%s: %s", what, dds_strretcode(rc));
}

// A random UUID v4 (the client makes goal and request ids).
static Uuid random_uuid(void) {
  Uuid id;
  FILE* f = fopen("/dev/urandom", "rb");
  if (f == NULL || fread(id.uuid, 1, sizeof id.uuid, f) != sizeof id.uuid)
    fail("cannot read 16 bytes from /dev/urandom for a goal id");
  fclose(f);
  id.uuid[6] = (uint8_t)((id.uuid[6] & 0x0f) | 0x40);
  id.uuid[8] = (uint8_t)((id.uuid[8] & 0x3f) | 0x80);
  return id;
}

static bool same_uuid(const Uuid* a, const Uuid* b) {
  return memcmp(a->uuid, b->uuid, sizeof a->uuid) == 0;
}

// The 8-4-4-4-12 hex form, for messages.
static const char* uuid_text(const Uuid* id, char text[37]) {
  char* p = text;
  for (int i = 0; i < 16; ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) *p++ = '-';
    p += sprintf(p, "%02x", id->uuid[i]);
  }
  return text;
}

// --- entities -------------------------------------------------------------------------------

// QoS as protocol/action_topics.cc sets it for the Fast DDS side; every policy explicit.
static dds_qos_t* request_qos(void) {
  dds_qos_t* qos = dds_create_qos();
  // A 48 MB goal can fill the writer's history: let write() wait for acknowledgements rather
  // than fail after Cyclone's default 100 ms.
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(30));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(qos, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return qos;
}

// goal_event, cancel_reply, result, servers: keyed, the last sample of every instance;
// _action/status: unkeyed, the last array.
static dds_qos_t* event_qos(void) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(5));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_resource_limits(qos, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return qos;
}

static dds_entity_t make_topic(dds_entity_t participant, const dds_topic_descriptor_t* type,
                               const char* action, const char* suffix) {
  char name[512];
  snprintf(name, sizeof name, "rt/%s/%s", action, suffix);
  dds_entity_t topic = dds_create_topic(participant, type, name, NULL, NULL);
  if (topic < 0) fail("cannot create topic %s: %s", name, dds_strretcode(topic));
  return topic;
}

static dds_entity_t make_writer(dds_entity_t participant, const dds_topic_descriptor_t* type,
                                const char* action, const char* suffix) {
  dds_qos_t* qos = request_qos();
  dds_entity_t writer =
      dds_create_writer(participant, make_topic(participant, type, action, suffix), qos, NULL);
  dds_delete_qos(qos);
  if (writer < 0) fail("cannot create a writer on %s: %s", suffix, dds_strretcode(writer));
  return writer;
}

static Input make_input(dds_entity_t participant, const dds_topic_descriptor_t* type,
                        const char* action, const char* suffix) {
  Input input;
  dds_qos_t* qos = event_qos();
  input.reader =
      dds_create_reader(participant, make_topic(participant, type, action, suffix), qos, NULL);
  dds_delete_qos(qos);
  if (input.reader < 0)
    fail("cannot create a reader on %s: %s", suffix, dds_strretcode(input.reader));
  input.waitset = dds_create_waitset(participant);
  check(input.waitset, "dds_create_waitset");
  dds_entity_t condition = dds_create_readcondition(input.reader, DDS_ANY_STATE);
  check(condition, "dds_create_readcondition");
  check(dds_waitset_attach(input.waitset, condition, 0), "dds_waitset_attach");
  return input;
}

static bool reader_matched(dds_entity_t reader) {
  dds_subscription_matched_status_t status;
  return dds_get_subscription_matched_status(reader, &status) == 0 && status.current_count > 0;
}

static bool writer_matched(dds_entity_t writer) {
  dds_publication_matched_status_t status;
  return dds_get_publication_matched_status(writer, &status) == 0 && status.current_count > 0;
}

// Takes samples until match() accepts one (and copies what it needs) or timeout_s passes.
// Samples it rejects (other goals' events, transient-local history) are dropped.
typedef bool (*MatchFn)(const void* sample, void* arg);

static bool await_sample(const Input* input, double timeout_s, MatchFn match, void* arg) {
  const double deadline = now_s() + timeout_s;
  for (;;) {
    enum { kBatch = 16 };
    void* samples[kBatch] = {NULL};  // NULL: Cyclone lends its own buffers
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(input->reader, samples, infos, kBatch, kBatch);
    check(n, "dds_take");
    bool found = false;
    for (int i = 0; i < n && !found; ++i)
      if (infos[i].valid_data && match(samples[i], arg)) found = true;
    if (n > 0) check(dds_return_loan(input->reader, samples, n), "dds_return_loan");
    if (found) return true;
    if (n == kBatch) continue;  // more may be waiting
    const double left = deadline - now_s();
    if (left <= 0) return false;
    const dds_return_t rc = dds_waitset_wait(input->waitset, NULL, 0, (dds_duration_t)(1e9 * left));
    check(rc, "dds_waitset_wait");
  }
}

// --- the server -----------------------------------------------------------------------------

enum { kMaxServers = 16 };

typedef struct {
  int64_t ready_at_ns;  // the latest unnamed_since (wall clock) of the servers seen
  char host[128];
  int workers;
  int count;  // distinct accepting servers seen
  Uuid ids[kMaxServers];
} ServerFound;

// Takes every accepting server's state; true once a new one was seen.
static bool match_server(const void* sample, void* arg) {
  const ServerState* state = sample;
  ServerFound* found = arg;
  if (!state->accepting) return false;
  for (int i = 0; i < found->count; ++i)
    if (same_uuid(&found->ids[i], &state->server_id)) return false;
  if (found->count == kMaxServers) return false;
  found->ids[found->count++] = state->server_id;
  const int64_t ready =
      (int64_t)state->unnamed_since.sec * 1000000000 + state->unnamed_since.nanosec;
  if (ready > found->ready_at_ns) found->ready_at_ns = ready;
  snprintf(found->host, sizeof found->host, "%s", state->host ? state->host : "");
  found->workers = state->workers;
  return true;
}

static int32_t writer_matches(dds_entity_t writer) {
  dds_publication_matched_status_t status;
  return dds_get_publication_matched_status(writer, &status) == 0 ? (int32_t)status.current_count
                                                                  : 0;
}

static void connect_client(Client* c, const Options* o) {
  c->participant = dds_create_participant((dds_domainid_t)o->domain, NULL, NULL);
  if (c->participant < 0)
    fail("cannot create a participant on domain %d: %s (is CYCLONEDDS_URI valid?)", o->domain,
         dds_strretcode(c->participant));
  const char* a = o->action;
  c->goal_writer = make_writer(
      c->participant, &graspga_interfaces_action_dds__PlanGrasps_SendGoal_Request__desc, a, "goal");
  c->cancel_writer =
      make_writer(c->participant, &graspga_interfaces_msg_dds__CancelRequest__desc, a, "cancel");
  c->events =
      make_input(c->participant, &graspga_interfaces_msg_dds__GoalEvent__desc, a, "goal_event");
  c->results = make_input(
      c->participant, &graspga_interfaces_action_dds__PlanGrasps_ResultMessage__desc, a, "result");
  c->replies =
      make_input(c->participant, &graspga_interfaces_msg_dds__CancelReply__desc, a, "cancel_reply");
  c->servers =
      make_input(c->participant, &graspga_interfaces_msg_dds__ServerState__desc, a, "servers");
  c->status =
      make_input(c->participant, &action_msgs_msg_dds__GoalStatusArray__desc, a, "_action/status");

  // Discovery: the goal topic is volatile, so a goal written before the server's reader has
  // matched would be lost. Wait for every endpoint to match, never a fixed sleep.
  const double start = now_s();
  const double deadline = start + c->timeout_s;
  if (o->first_match) {
    // The race a ROS 2 client runs after wait_for_action_server: one match, then the goal. A
    // goal naming no server that reaches a server that is not its owner is taken over by the
    // next server in rendezvous order once its owner has not listed it in time.
    while (!(writer_matched(c->goal_writer) && reader_matched(c->events.reader) &&
             reader_matched(c->results.reader))) {
      if (now_s() > deadline)
        fail("no graspga server matched on domain %d within %.0f s", o->domain, c->timeout_s);
      sleep_s(0.001);
    }
    printf("connected at the first match: domain %d, action %s, matched in %.0f ms\n", o->domain, a,
           1e3 * (now_s() - start));
    return;
  }
  while (!(writer_matched(c->goal_writer) && writer_matched(c->cancel_writer) &&
           reader_matched(c->events.reader) && reader_matched(c->results.reader) &&
           reader_matched(c->replies.reader) && reader_matched(c->servers.reader) &&
           reader_matched(c->status.reader))) {
    if (now_s() > deadline)
      fail(
          "no graspga server matched on domain %d, action %s within %.0f s (goal writer %s, "
          "goal_event reader %s, result reader %s, servers reader %s)",
          o->domain, a, c->timeout_s, writer_matched(c->goal_writer) ? "matched" : "unmatched",
          reader_matched(c->events.reader) ? "matched" : "unmatched",
          reader_matched(c->results.reader) ? "matched" : "unmatched",
          reader_matched(c->servers.reader) ? "matched" : "unmatched");
    sleep_s(0.005);
  }
  const double matched = now_s();
  // A server takes goals that name no server only from its unnamed_since on (it first lets
  // discovery of other servers settle): wait for that too, so the first goal's figures are
  // the wire's, not the settling time.
  // A goal naming no server reaches the servers its writer has matched: wait for the states of
  // the servers expected, and for the goal writer to have matched that many readers (seeing a
  // server's state does not mean the goal writer has matched its goal reader).
  ServerFound server;
  memset(&server, 0, sizeof server);
  while (server.count < o->servers) {
    if (!await_sample(&c->servers, deadline - now_s(), match_server, &server))
      fail("%d of %d ServerState_ of accepting servers on rt/%s/servers within %.0f s",
           server.count, o->servers, a, c->timeout_s);
  }
  while (writer_matches(c->goal_writer) < server.count) {
    if (now_s() > deadline)
      fail("the goal writer matched %d of %d servers' goal readers within %.0f s",
           (int)writer_matches(c->goal_writer), server.count, c->timeout_s);
    sleep_s(0.002);
  }
  const double wait_s = (double)(server.ready_at_ns - dds_time()) * 1e-9;
  if (wait_s > c->timeout_s) fail("the server takes unnamed goals only in %.1f s", wait_s);
  sleep_s(wait_s);
  printf(
      "connected: domain %d, action %s, %d servers (one on %s with %d workers); matched in %.0f "
      "ms, ready after %.0f ms\n",
      o->domain, a, server.count, server.host, server.workers, 1e3 * (matched - start),
      1e3 * (now_s() - start));
}

// --- goals ----------------------------------------------------------------------------------

typedef struct {
  long points;
  int population;
  int generations;
  int feedback_every;
  double time_limit_s;
} GoalSpec;

// points on a sphere of radius 0.05 m (Fibonacci lattice), normals unit and inward.
static void fill_sphere(double* positions, double* normals, long n) {
  const double golden = 3.14159265358979323846 * (3.0 - sqrt(5.0));  // M_PI is not C11
  for (long i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * ((double)i + 0.5) / (double)n;
    const double r = sqrt(1.0 - z * z);
    const double phi = golden * (double)i;
    const double u[3] = {r * cos(phi), r * sin(phi), z};
    for (int k = 0; k < 3; ++k) {
      positions[3 * i + k] = 0.05 * u[k];
      normals[3 * i + k] = -u[k];
    }
  }
}

// Sends a goal; every number is set, since the server takes numeric zeros as sent.
static Uuid send_goal(Client* c, const GoalSpec* spec) {
  GoalRequest request;
  memset(&request, 0, sizeof request);  // client_id and server_id zero: foreign, any server
  request.goal_id = random_uuid();
  graspga_interfaces_msg_dds__ObjectPoints_* target = &request.goal.target;
  target->name = "cyclone_sphere";
  target->source = "graspga-cyclone-client";
  const uint32_t values = (uint32_t)(3 * spec->points);
  double* positions = malloc(sizeof(double) * values);
  double* normals = malloc(sizeof(double) * values);
  if (positions == NULL || normals == NULL) fail("out of memory for %ld points", spec->points);
  fill_sphere(positions, normals, spec->points);
  target->positions = (dds_sequence_double){values, values, positions, false};
  target->normals = (dds_sequence_double){values, values, normals, false};
  request.goal.contact_model.friction_half_angle_deg = 10.0;
  request.goal.contact_model.cone_edges = 8;
  request.goal.contact_model.metric = "L1";
  graspga_interfaces_msg_dds__SearchParameters_* search = &request.goal.search;
  search->method = "ga";
  search->seed = 1;
  search->population = spec->population;
  search->generations = spec->generations;
  search->crossover_probability = 0.9;
  search->mutation_probability = 0.48;
  search->selection = "paper";
  search->top_k = 20;
  search->feedback_every = spec->feedback_every;
  search->time_limit_s = spec->time_limit_s;
  search->mutation_scheme = "galib";
  request.goal.hand.fingers = 4;  // no limits: zero lengths and empty sequences
  request.goal.frame.frame_id = "object";
  request.goal.frame.unit = "m";
  const dds_return_t rc = dds_write(c->goal_writer, &request);
  free(positions);
  free(normals);
  if (rc < 0) fail("writing a %ld-point goal: %s", spec->points, dds_strretcode(rc));
  return request.goal_id;
}

typedef struct {
  Uuid goal_id;
  bool accepted;
  char reason[512];
} EventFound;

static bool match_event(const void* sample, void* arg) {
  const GoalEvent* event = sample;
  EventFound* found = arg;
  if (!same_uuid(&event->goal_id, &found->goal_id)) return false;
  found->accepted = event->accepted;
  snprintf(found->reason, sizeof found->reason, "%s", event->reason ? event->reason : "");
  return true;
}

typedef struct {
  Uuid goal_id;
  int status;
  char message[512];
  uint32_t grasps;
  uint32_t generations;
  double best_epsilon;
  double elapsed_s;
} ResultFound;

static bool match_result(const void* sample, void* arg) {
  const ResultMessage* message = sample;
  ResultFound* found = arg;
  if (!same_uuid(&message->goal_id, &found->goal_id)) return false;
  const graspga_interfaces_action_dds__PlanGrasps_Result_* result = &message->result;
  found->status = message->status;
  snprintf(found->message, sizeof found->message, "%s", result->message ? result->message : "");
  found->grasps = result->grasps._length;
  found->generations = result->generations._length;
  found->best_epsilon = result->grasps._length > 0 ? result->grasps._buffer[0].epsilon : 0.0;
  found->elapsed_s = result->elapsed_s;
  return true;
}

static EventFound await_event(Client* c, const Uuid* goal_id, double timeout_s) {
  char text[37];
  EventFound event;
  memset(&event, 0, sizeof event);
  event.goal_id = *goal_id;
  if (!await_sample(&c->events, timeout_s, match_event, &event))
    fail("no GoalEvent_ for goal %s within %.0f s", uuid_text(goal_id, text), timeout_s);
  return event;
}

static ResultFound await_result(Client* c, const Uuid* goal_id, double timeout_s) {
  char text[37];
  ResultFound result;
  memset(&result, 0, sizeof result);
  result.goal_id = *goal_id;
  if (!await_sample(&c->results, timeout_s, match_result, &result))
    fail("no result for goal %s within %.0f s", uuid_text(goal_id, text), timeout_s);
  return result;
}

static void expect_accepted(const EventFound* event) {
  char text[37];
  if (!event->accepted)
    fail("goal %s was rejected: %s", uuid_text(&event->goal_id, text), event->reason);
}

// --- modes ----------------------------------------------------------------------------------

static int compare_doubles(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

// Nearest-rank percentile of sorted values.
static double percentile(const double* sorted, int n, double p) {
  int rank = (int)ceil(p / 100.0 * n);
  if (rank < 1) rank = 1;
  return sorted[rank - 1];
}

static void print_figures(const char* what, double* ms, int n) {
  qsort(ms, (size_t)n, sizeof *ms, compare_doubles);
  printf("%s: median %.1f ms, p95 %.1f ms, max %.1f ms (%d runs)\n", what, percentile(ms, n, 50),
         percentile(ms, n, 95), ms[n - 1], n);
}

// A wait that only the wire makes long: over --max-gap, a reader probably missed a heartbeat
// (Cyclone drops the first one it gets before it has discovered the writer) and waited for the
// next periodic one (Fast DDS's default period is 3 s, graspga's writers use 100 ms).
static void check_gap(const Options* o, const char* what, double seconds) {
  if (o->max_gap_s > 0 && seconds > o->max_gap_s)
    fail("%s took %.0f ms, over --max-gap %.0f ms: a stall (a missed heartbeat?)", what,
         1e3 * seconds, 1e3 * o->max_gap_s);
}

static int run_plan(Client* c, const Options* o) {
  const GoalSpec spec = {o->points > 0 ? o->points : 400, 100, 100, 1, 0.0};
  double* accept_ms = calloc((size_t)o->runs, sizeof(double));
  double* result_ms = calloc((size_t)o->runs, sizeof(double));
  double* overhead_ms = calloc((size_t)o->runs, sizeof(double));
  if (accept_ms == NULL || result_ms == NULL || overhead_ms == NULL) fail("out of memory");
  int stalls = 0;
  double worst_gap = 0;
  int worst_run = 0;
  for (int run = 0; run < o->runs; ++run) {
    const double sent = now_s();
    const Uuid id = send_goal(c, &spec);
    const EventFound event = await_event(c, &id, c->timeout_s);
    const double accepted = now_s();
    expect_accepted(&event);
    const ResultFound result = await_result(c, &id, c->timeout_s);
    const double done = now_s();
    char text[37];
    if (result.status != kStatusSucceeded)
      fail("run %d: goal %s ended with status %d, not 4 (succeeded): %s", run + 1,
           uuid_text(&id, text), result.status, result.message);
    if (result.grasps == 0) fail("run %d: the result has no grasps (%s)", run + 1, result.message);
    accept_ms[run] = 1e3 * (accepted - sent);
    result_ms[run] = 1e3 * (done - accepted);
    overhead_ms[run] = result_ms[run] - 1e3 * result.elapsed_s;
    // The wire's share: the wait for the acceptance, or for the result less the server's
    // search time (which the load of the machine, not DDS, stretches). A missed heartbeat adds
    // the writer's heartbeat period to one of them.
    const double gap = fmax(accepted - sent, done - accepted - result.elapsed_s);
    if (gap > 1.0) ++stalls;
    if (gap > worst_gap) {
      worst_gap = gap;
      worst_run = run + 1;
    }
    printf(
        "run %2d: send->accepted %7.1f ms, accepted->result %7.1f ms (search %.1f ms, %u grasps, "
        "best epsilon %.4f)\n",
        run + 1, accept_ms[run], result_ms[run], 1e3 * result.elapsed_s, result.grasps,
        result.best_epsilon);
  }
  print_figures("send->accepted", accept_ms, o->runs);
  print_figures("accepted->result latency", result_ms, o->runs);
  // The latency less the server's own search time: queueing, the result's trip, the waits.
  print_figures("accepted->result less search", overhead_ms, o->runs);
  printf("runs with a gap > 1 s (send->accepted or accepted->result less search): %d of %d\n",
         stalls, o->runs);
  free(accept_ms);
  free(result_ms);
  free(overhead_ms);
  char what[64];
  snprintf(what, sizeof what, "run %d's wait on the wire", worst_run);
  check_gap(o, what, worst_gap);
  return 0;
}

static int run_rejected(Client* c, const Options* o) {
  const GoalSpec spec = {400, 1, 100, 1, 0.0};
  const double sent = now_s();
  const Uuid id = send_goal(c, &spec);
  const EventFound event = await_event(c, &id, c->timeout_s);
  check_gap(o, "the rejection", now_s() - sent);
  if (event.accepted) fail("a goal with population 1 was accepted");
  if (strstr(event.reason, "population: 1 is outside") == NULL)
    fail("the rejection's reason does not name the population: '%s'", event.reason);
  printf("rejected as expected: %s\n", event.reason);
  return 0;
}

typedef struct {
  Uuid request_id;
  int return_code;
  uint32_t canceling;
} ReplyFound;

static bool match_reply(const void* sample, void* arg) {
  const CancelReply* reply = sample;
  ReplyFound* found = arg;
  if (!same_uuid(&reply->request_id, &found->request_id)) return false;
  found->return_code = reply->return_code;
  found->canceling = reply->goals_canceling._length;
  return true;
}

typedef struct {
  Uuid goal_id;
  int status;
} StatusFound;

static bool match_executing(const void* sample, void* arg) {
  const GoalStatusArray* array = sample;
  StatusFound* found = arg;
  for (uint32_t i = 0; i < array->status_list._length; ++i) {
    const action_msgs_msg_dds__GoalStatus_* entry = &array->status_list._buffer[i];
    if (same_uuid(&entry->goal_info.goal_id, &found->goal_id)) {
      found->status = entry->status;
      return entry->status == kStatusExecuting;
    }
  }
  return false;
}

static int run_cancel(Client* c, const Options* o) {
  // The time limit ends the goal (status aborted, not canceled) if the cancel goes unheard.
  const GoalSpec spec = {400, 100, 100000, 10, 60.0};
  const double submitted = now_s();
  const Uuid id = send_goal(c, &spec);
  const EventFound event = await_event(c, &id, c->timeout_s);
  check_gap(o, "the acceptance", now_s() - submitted);
  expect_accepted(&event);
  // Cancel it running, not queued (a queued goal ends at once, without a search to stop): wait
  // until the status array says executing.
  StatusFound status = {id, 0};
  if (!await_sample(&c->status, c->timeout_s, match_executing, &status))
    fail("the accepted goal is not executing within %.0f s (last status %d)", c->timeout_s,
         status.status);
  CancelRequest cancel;
  memset(&cancel, 0, sizeof cancel);  // client_id zero; server_id zero: every server
  cancel.request_id = random_uuid();
  cancel.goal_id = id;
  const double sent = now_s();
  check(dds_write(c->cancel_writer, &cancel), "writing the CancelRequest_");
  ReplyFound reply;
  memset(&reply, 0, sizeof reply);
  reply.request_id = cancel.request_id;
  if (!await_sample(&c->replies, c->timeout_s, match_reply, &reply))
    fail("no CancelReply_ to the cancel request within %.0f s", c->timeout_s);
  const double replied = now_s();
  check_gap(o, "the cancel reply", replied - sent);
  if (reply.return_code != 0)
    fail("the CancelReply_ has return code %d, not 0 (ERROR_NONE)", reply.return_code);
  const ResultFound result = await_result(c, &id, c->timeout_s);
  const double done = now_s();
  // A running goal stops after its current generation (milliseconds here).
  check_gap(o, "the canceled goal's result", done - replied);
  if (result.status != kStatusCanceled)
    fail("the canceled goal ended with status %d, not 5 (canceled): %s", result.status,
         result.message);
  printf(
      "canceled: reply after %.1f ms (%u goals canceling), result after %.1f ms, %u generation "
      "records: %s\n",
      1e3 * (replied - sent), reply.canceling, 1e3 * (done - sent), result.generations,
      result.message);
  return 0;
}

static int run_large(Client* c, const Options* o) {
  const GoalSpec spec = {o->points > 0 ? o->points : 1000000, 20, 2, 1, 0.0};
  const double start = now_s();
  const Uuid id = send_goal(c, &spec);
  const double written = now_s();
  const EventFound event = await_event(c, &id, c->timeout_s);
  const double accepted = now_s();
  expect_accepted(&event);
  const ResultFound result = await_result(c, &id, c->timeout_s);
  const double done = now_s();
  if (result.status != kStatusSucceeded)
    fail("the %ld-point goal ended with status %d, not 4 (succeeded): %s", spec.points,
         result.status, result.message);
  printf(
      "large: %ld points (%.0f MB): write %.0f ms, send->accepted %.0f ms, accepted->result "
      "%.0f ms (search %.0f ms), total %.0f ms, %u grasps\n",
      spec.points, 48.0 * (double)spec.points / 1e6, 1e3 * (written - start),
      1e3 * (accepted - start), 1e3 * (done - accepted), 1e3 * result.elapsed_s,
      1e3 * (done - start), result.grasps);
  return 0;
}

// Mode goals: --runs goals at once, then every result; prints each result's best epsilon in
// full (for a comparison with graspga-offline on --points-out) and counts results that came
// for a goal that had one already (a goal run to the end on two servers).
static int run_goals(Client* c, const Options* o) {
  const GoalSpec spec = {o->points > 0 ? o->points : 300, 40, o->generations, 10, 0.0};
  if (o->points_out != NULL) {
    FILE* out = fopen(o->points_out, "w");
    if (out == NULL) fail("cannot write %s", o->points_out);
    double* positions = malloc(sizeof(double) * 3 * (size_t)spec.points);
    double* normals = malloc(sizeof(double) * 3 * (size_t)spec.points);
    if (positions == NULL || normals == NULL) fail("out of memory");
    fill_sphere(positions, normals, spec.points);
    for (long i = 0; i < spec.points; ++i)
      fprintf(out, "%.17g %.17g %.17g %.17g %.17g %.17g\n", positions[3 * i], positions[3 * i + 1],
              positions[3 * i + 2], normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    fclose(out);
    free(positions);
    free(normals);
  }
  Uuid* ids = calloc((size_t)o->runs, sizeof(Uuid));
  bool* done = calloc((size_t)o->runs, sizeof(bool));
  if (ids == NULL || done == NULL) fail("out of memory");
  const double start = now_s();
  for (int run = 0; run < o->runs; ++run) ids[run] = send_goal(c, &spec);
  int finished = 0, extra = 0;
  const double deadline = start + c->timeout_s;
  // Results in any order: take every result sample, one by one.
  while (finished < o->runs) {
    enum { kBatch = 16 };
    void* samples[kBatch] = {NULL};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(c->results.reader, samples, infos, kBatch, kBatch);
    check(n, "dds_take");
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const ResultMessage* message = samples[i];
      for (int run = 0; run < o->runs; ++run) {
        if (!same_uuid(&ids[run], &message->goal_id)) continue;
        if (done[run]) {
          ++extra;
          break;
        }
        done[run] = true;
        ++finished;
        char text[37];
        const double best =
            message->result.grasps._length > 0 ? message->result.grasps._buffer[0].epsilon : 0.0;
        printf("result %s status %d best_epsilon %.17g grasps %u after %.0f ms\n",
               uuid_text(&ids[run], text), message->status, best, message->result.grasps._length,
               1e3 * (now_s() - start));
        break;
      }
    }
    if (n > 0) check(dds_return_loan(c->results.reader, samples, n), "dds_return_loan");
    if (n == kBatch) continue;
    const double left = deadline - now_s();
    if (left <= 0)
      fail("%d of %d goals got no result within %.0f s", o->runs - finished, o->runs, c->timeout_s);
    check(dds_waitset_wait(c->results.waitset, NULL, 0, (dds_duration_t)(1e9 * fmin(left, 0.2))),
          "dds_waitset_wait");
  }
  // A second result of a goal arrives soon after the first, if ever: drain a while.
  const double drain_until = now_s() + 1.5;
  while (now_s() < drain_until) {
    enum { kBatch = 16 };
    void* samples[kBatch] = {NULL};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(c->results.reader, samples, infos, kBatch, kBatch);
    check(n, "dds_take");
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const ResultMessage* message = samples[i];
      for (int run = 0; run < o->runs; ++run)
        if (same_uuid(&ids[run], &message->goal_id)) ++extra;
    }
    if (n > 0) check(dds_return_loan(c->results.reader, samples, n), "dds_return_loan");
    sleep_s(0.05);
  }
  printf("goals %d results %d extra_results %d in %.0f ms\n", o->runs, finished, extra,
         1e3 * (now_s() - start));
  free(ids);
  free(done);
  return 0;
}

// --- main -----------------------------------------------------------------------------------

static void usage(const char* why) {
  fprintf(stderr,
          "graspga-cyclone-client: %s\n"
          "usage: graspga-cyclone-client plan|rejected|cancel|large|goals [--domain N] "
          "[--action-name NAME]\n"
          "       [--runs N] [--points N] [--timeout S] [--max-gap S] [--servers N]\n"
          "       [--first-match 1] [--points-out FILE] [--generations N]\n",
          why);
  exit(2);
}

static double number_arg(const char* flag, const char* text, double low, double high) {
  char* end = NULL;
  errno = 0;
  const double value = strtod(text, &end);
  if (errno != 0 || end == text || *end != '\0' || value < low || value > high) {
    char why[256];
    snprintf(why, sizeof why, "%s: '%s' is not a number in [%g, %g]", flag, text, low, high);
    usage(why);
  }
  return value;
}

int main(int argc, char** argv) {
  setvbuf(stdout, NULL, _IOLBF, 0);  // progress lines in order with errors, also in ctest logs
  Options o = {0, "graspga/plan_grasps", NULL, 1, 0, 0.0, 0.0, 1, false, NULL, 200};
  for (int i = 1; i < argc; ++i) {
    const char* arg = argv[i];
    if (arg[0] != '-') {
      if (o.mode != NULL) usage("more than one mode given");
      o.mode = arg;
      continue;
    }
    if (i + 1 >= argc) usage("an option lacks its value");
    const char* value = argv[++i];
    if (strcmp(arg, "--domain") == 0) {
      o.domain = (int)number_arg(arg, value, 0, 232);
    } else if (strcmp(arg, "--action-name") == 0) {
      o.action = value;
    } else if (strcmp(arg, "--runs") == 0) {
      o.runs = (int)number_arg(arg, value, 1, 100000);
    } else if (strcmp(arg, "--points") == 0) {
      o.points = (long)number_arg(arg, value, 4, 2e6);
    } else if (strcmp(arg, "--timeout") == 0) {
      o.timeout_s = number_arg(arg, value, 0.1, 3600);
    } else if (strcmp(arg, "--max-gap") == 0) {
      o.max_gap_s = number_arg(arg, value, 0, 3600);
    } else if (strcmp(arg, "--servers") == 0) {
      o.servers = (int)number_arg(arg, value, 1, kMaxServers);
    } else if (strcmp(arg, "--first-match") == 0) {
      o.first_match = number_arg(arg, value, 0, 1) != 0;
    } else if (strcmp(arg, "--points-out") == 0) {
      o.points_out = value;
    } else if (strcmp(arg, "--generations") == 0) {
      o.generations = (int)number_arg(arg, value, 1, 1000000);
    } else {
      usage("unknown option");
    }
  }
  if (o.mode == NULL) usage("no mode given");
  int (*run)(Client*, const Options*) = NULL;
  double default_timeout = 30;
  if (strcmp(o.mode, "plan") == 0) {
    run = run_plan;
  } else if (strcmp(o.mode, "rejected") == 0) {
    run = run_rejected;
  } else if (strcmp(o.mode, "cancel") == 0) {
    run = run_cancel;
  } else if (strcmp(o.mode, "goals") == 0) {
    run = run_goals;
  } else if (strcmp(o.mode, "large") == 0) {
    run = run_large;
    default_timeout = 120;  // 48 MB each way through UDP
  } else {
    usage("unknown mode (expected plan, rejected, cancel, large or goals)");
  }
  Client c;
  c.timeout_s = o.timeout_s > 0 ? o.timeout_s : default_timeout;
  connect_client(&c, &o);
  const int status = run(&c, &o);
  check(dds_delete(c.participant), "dds_delete");
  printf("%s: ok\n", o.mode);
  return status;
}
