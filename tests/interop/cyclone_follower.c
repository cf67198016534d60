/*
 * sunfleet-cyclone-follower: a second DDS vendor (Eclipse Cyclone DDS, libddsc) following the
 * vehicles' Telemetry, with types that idlc generated from the same idl/sunfleet.idl. It prints
 * one line per instance event, each with the key Cyclone maps the event to:
 *   matched: 1 writer(s)
 *   uav1: ALIVE (first sample, stamp_s 0.020)
 *   uav1: 50 sample(s), stamp_s 1.000
 *   uav1: NOT_ALIVE_DISPOSED after 150 sample(s)
 *   uav1: NOT_ALIVE_NO_WRITERS after 150 sample(s)
 * and ends with exit 0 once every instance it saw has left (disposed or without writers) and no
 * writer is matched any more, exit 1 when --seconds pass first, exit 2 on bad arguments.
 */
#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dds/dds.h>
#include <dds/version.h>

#include "sunfleet.h"

/*
 * Loopback only, like the project's default Fast DDS profile: no packet leaves 127.0.0.0/8.
 * Discovery by unicast to 127.0.0.1 without multicast; the participant indices 0..119 that the
 * peer expands to are the ports of Fast DDS's participant ids 0..119 (its maxInitialPeersRange),
 * so both vendors send their announcements to each other's ports. No shared memory (iceoryx).
 */
static const char config_head[] =
    "<CycloneDDS><Domain id=\"any\">"
    "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "<SharedMemory><Enable>false</Enable></SharedMemory>";
static const char config_tail[] = "</Domain></CycloneDDS>";

enum { max_instances = 64, max_key = 256, batch = 64 };

struct instance {
  dds_instance_handle_t handle;
  char key[max_key];
  unsigned long samples;
  dds_instance_state_t state;
  bool announced; /* its ALIVE line was printed */
};

struct follower {
  dds_entity_t reader;
  struct instance instances[max_instances];
  int count;
};

static const char* state_name(dds_instance_state_t state) {
  switch (state) {
    case DDS_IST_ALIVE: return "ALIVE";
    case DDS_IST_NOT_ALIVE_DISPOSED: return "NOT_ALIVE_DISPOSED";
    case DDS_IST_NOT_ALIVE_NO_WRITERS: return "NOT_ALIVE_NO_WRITERS";
  }
  return "UNKNOWN";
}

/* The key of an instance as Cyclone maps it back from the handle: the interop question itself. */
static void key_of(dds_entity_t reader, dds_instance_handle_t handle, char* key) {
  sunfleet_msg_Telemetry sample;
  memset(&sample, 0, sizeof sample);
  const dds_return_t rc = dds_instance_get_key(reader, handle, &sample);
  if (rc == DDS_RETCODE_OK) {
    snprintf(key, max_key, "%s", sample.vehicle_id);
    dds_sample_free(&sample, &sunfleet_msg_Telemetry_desc, DDS_FREE_CONTENTS);
  } else {
    snprintf(key, max_key, "<no key for instance %llx: %s>", (unsigned long long)handle, dds_strretcode(rc));
  }
}

static struct instance* instance_of(struct follower* f, dds_instance_handle_t handle) {
  for (int i = 0; i < f->count; ++i) {
    if (f->instances[i].handle == handle) return &f->instances[i];
  }
  if (f->count == max_instances) {
    fprintf(stderr, "follower: more than %d instances; ignoring instance %llx\n", max_instances,
            (unsigned long long)handle);
    return NULL;
  }
  struct instance* in = &f->instances[f->count++];
  in->handle = handle;
  key_of(f->reader, handle, in->key);
  in->samples = 0;
  in->state = DDS_IST_ALIVE;
  in->announced = false;
  return in;
}

static void on_sample(struct follower* f, const sunfleet_msg_Telemetry* t, const dds_sample_info_t* info) {
  struct instance* in = instance_of(f, info->instance_handle);
  if (in == NULL) return;
  if (info->valid_data) {
    ++in->samples;
    if (strcmp(in->key, t->vehicle_id) != 0) {
      printf("%s: sample with vehicle_id '%s' on this instance\n", in->key, t->vehicle_id);
    }
    if (!in->announced || in->state != DDS_IST_ALIVE) {
      printf("%s: ALIVE (%s, stamp_s %.3f)\n", in->key, in->announced ? "back" : "first sample", t->stamp_s);
      in->announced = true;
    }
    if (in->samples % 50 == 0) printf("%s: %lu sample(s), stamp_s %.3f\n", in->key, in->samples, t->stamp_s);
  } else {
    printf("%s: invalid sample (no data), instance state %s\n", in->key, state_name(info->instance_state));
  }
  if (info->instance_state != in->state) {
    printf("%s: %s after %lu sample(s)\n", in->key, state_name(info->instance_state), in->samples);
    in->state = info->instance_state;
  }
}

static bool all_left(const struct follower* f) {
  if (f->count == 0) return false;
  for (int i = 0; i < f->count; ++i) {
    if (f->instances[i].state == DDS_IST_ALIVE) return false;
  }
  return true;
}

static int usage(const char* why) {
  fprintf(stderr,
          "sunfleet-cyclone-follower: %s\n"
          "usage: sunfleet-cyclone-follower --domain ID [--seconds S] [--trace FILE]\n",
          why);
  return 2;
}

static bool parse_long(const char* text, long lo, long hi, long* value) {
  char* end = NULL;
  errno = 0;
  const long v = strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) return false;
  *value = v;
  return true;
}

int main(int argc, char** argv) {
  long domain = -1;
  long seconds = 30;
  const char* trace = NULL;
  for (int i = 1; i < argc; ++i) {
    if (i + 1 == argc) return usage("an option without its value");
    const char* value = argv[++i];
    if (strcmp(argv[i - 1], "--domain") == 0) {
      if (!parse_long(value, 0, 231, &domain)) return usage("--domain must be an integer in 0..231");
    } else if (strcmp(argv[i - 1], "--seconds") == 0) {
      if (!parse_long(value, 1, 3600, &seconds)) return usage("--seconds must be an integer in 1..3600");
    } else if (strcmp(argv[i - 1], "--trace") == 0) {
      trace = value;
    } else {
      return usage("unknown option");
    }
  }
  if (domain < 0) return usage("--domain is required");

  /* --trace: Cyclone's full trace (what it did with each received submessage) into FILE. */
  char config[2048];
  const int n = trace ? snprintf(config, sizeof config, "%s<Tracing><Category>trace</Category><OutputFile>%s</OutputFile></Tracing>%s",
                                 config_head, trace, config_tail)
                      : snprintf(config, sizeof config, "%s%s", config_head, config_tail);
  if (n < 0 || (size_t)n >= sizeof config) return usage("--trace path too long");

  setvbuf(stdout, NULL, _IOLBF, 0);
  const dds_entity_t dom = dds_create_domain((dds_domainid_t)domain, config);
  if (dom < 0) {
    fprintf(stderr, "follower: cannot create domain %ld: %s\n", domain, dds_strretcode(dom));
    return 1;
  }
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "follower: cannot join domain %ld: %s\n", domain, dds_strretcode(participant));
    return 1;
  }
  const dds_entity_t topic = dds_create_topic(participant, &sunfleet_msg_Telemetry_desc, "sunfleet/telemetry", NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "follower: cannot create topic sunfleet/telemetry: %s\n", dds_strretcode(topic));
    dds_delete(dom);
    return 1;
  }
  /* Best effort and volatile like Fast DDS's telemetry_writer; depth 1 like telemetry_reader. */
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  struct follower f = {.reader = dds_create_reader(participant, topic, qos, NULL), .count = 0};
  dds_delete_qos(qos);
  if (f.reader < 0) {
    fprintf(stderr, "follower: cannot create a Telemetry reader: %s\n", dds_strretcode(f.reader));
    dds_delete(dom);
    return 1;
  }
  printf("follower: Cyclone DDS %s on domain %ld, loopback only, reading sunfleet/telemetry\n", DDS_VERSION, domain);

  const dds_time_t end = dds_time() + DDS_SECS(seconds);
  uint32_t matched = 0;
  bool done = false;
  while (!done && dds_time() < end) {
    dds_subscription_matched_status_t m;
    if (dds_get_subscription_matched_status(f.reader, &m) == DDS_RETCODE_OK && m.current_count != matched) {
      matched = m.current_count;
      printf("matched: %u writer(s)\n", matched);
    }
    dds_requested_incompatible_qos_status_t q;
    if (dds_get_requested_incompatible_qos_status(f.reader, &q) == DDS_RETCODE_OK && q.total_count_change > 0) {
      printf("incompatible QoS offered (policy id %u)\n", q.last_policy_id);
    }
    void* samples[batch] = {NULL};
    dds_sample_info_t infos[batch];
    const dds_return_t taken = dds_take(f.reader, samples, infos, batch, batch);
    if (taken < 0) {
      fprintf(stderr, "follower: take failed: %s\n", dds_strretcode(taken));
      break;
    }
    for (int i = 0; i < taken; ++i) on_sample(&f, samples[i], &infos[i]);
    if (taken > 0) dds_return_loan(f.reader, samples, taken);
    done = all_left(&f) && matched == 0;
    if (taken == 0 && !done) dds_sleepfor(DDS_MSECS(10));
  }
  for (int i = 0; i < f.count; ++i) {
    printf("%s: %s at the end, %lu sample(s)\n", f.instances[i].key, state_name(f.instances[i].state),
           f.instances[i].samples);
  }
  if (!done) printf("follower: %ld s passed before every instance had left\n", seconds);
  dds_delete(dom);
  return done ? 0 : 1;
}
