/* lock.c - one writer per output: the lock file, its lease and its takeover (rules in
 * lock.h). Plain POSIX: link() to create, rename() to take over, pwrite() to heartbeat, and
 * a probe file's mtime as the file system's clock. */
#define _GNU_SOURCE /* flock, pthread with -std=c11 */
#include "isosweep/lock.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include <xxhash.h>

#define LOCK_BYTES 512
#define MAGIC "isosweep-lock 1"

typedef struct holder {
    int valid; /* parsed and its checksum matches */
    char host[128], boot[64], start[32], slurm_job[32];
    long pid, slurm_restart; /* slurm_restart -1: not under Slurm */
    unsigned long long pid_start, beat, token;
    double lease_s;
} holder;

struct isw_lock {
    char path[4096], probe[4096];
    int fd;
    ino_t ino;
    double lease_s, fail_stop_s;
    volatile sig_atomic_t *stop;
    holder me;
    pthread_t th;
    int th_started, quit, lost;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    double valid_until, lost_at; /* monotonic */
    char why[400];
};

/* ---- who we are ---- */

static void read_small(const char *path, char *buf, size_t n)
{
    buf[0] = '\0';
    FILE *fp = fopen(path, "r");
    if (!fp) return;
    if (!fgets(buf, (int)n, fp)) buf[0] = '\0';
    fclose(fp);
    buf[strcspn(buf, "\n")] = '\0';
}

/* /proc/PID/stat of pid from field 3 on (the state letter first; the command name before it
 * may hold spaces), into buf; NULL when pid has no such file. */
static const char *proc_stat_fields(long pid, char *buf, size_t n)
{
    char p[64];
    snprintf(p, sizeof p, "/proc/%ld/stat", pid);
    FILE *fp = fopen(p, "r");
    if (!fp) return NULL;
    size_t got = fread(buf, 1, n - 1, fp);
    fclose(fp);
    buf[got] = '\0';
    const char *s = strrchr(buf, ')');
    return s && s[1] == ' ' ? s + 2 : NULL;
}

/* The state letter of pid (R, S, D, Z, ...), or 0 when unknown. */
static char proc_state(long pid)
{
    char buf[1024];
    const char *s = proc_stat_fields(pid, buf, sizeof buf);
    return s ? s[0] : 0;
}

/* Field 22 of /proc/PID/stat: the process's start in clock ticks after boot (0: unknown). */
static unsigned long long proc_start(long pid)
{
    char buf[1024];
    const char *s = proc_stat_fields(pid, buf, sizeof buf);
    if (!s) return 0;
    int field = 3;
    for (; *s && field < 22; s++)
        if (*s == ' ') field++;
    return field == 22 ? strtoull(s, NULL, 10) : 0;
}

static void utc_text(time_t t, char *buf, size_t n)
{
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

static void self_holder(holder *h, double lease_s)
{
    memset(h, 0, sizeof *h);
    h->valid = 1;
    if (gethostname(h->host, sizeof h->host - 1) != 0) snprintf(h->host, sizeof h->host, "?");
    for (char *c = h->host; *c; c++)
        if (*c == '\n' || *c == ' ') *c = '_';
    read_small("/proc/sys/kernel/random/boot_id", h->boot, sizeof h->boot);
    if (!h->boot[0]) snprintf(h->boot, sizeof h->boot, "-");
    h->pid = (long)getpid();
    h->pid_start = proc_start(h->pid);
    utc_text(time(NULL), h->start, sizeof h->start);
    const char *job = getenv("SLURM_JOB_ID"), *rc = getenv("SLURM_RESTART_COUNT");
    snprintf(h->slurm_job, sizeof h->slurm_job, "%s", job && *job ? job : "-");
    for (char *c = h->slurm_job; *c; c++)
        if (*c == '\n' || *c == ' ') *c = '_';
    h->slurm_restart = job && *job ? (rc && *rc ? strtol(rc, NULL, 10) : 0) : -1;
    h->lease_s = lease_s;
    unsigned long long tok = 0;
    int fd = open("/dev/urandom", O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
        if (read(fd, &tok, sizeof tok) != (ssize_t)sizeof tok) tok = 0;
        close(fd);
    }
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    h->token = tok ^ ((unsigned long long)ts.tv_nsec << 20) ^ (unsigned long long)h->pid ^
               (unsigned long long)ts.tv_sec;
}

/* ---- the file's text ---- */

static void encode(const holder *h, char *buf)
{
    char beat_time[32];
    utc_text(time(NULL), beat_time, sizeof beat_time);
    int n = snprintf(buf, LOCK_BYTES,
                     MAGIC "\nhost=%s\nboot_id=%s\npid=%ld\npid_start=%llu\nstart=%s\n"
                           "slurm_job=%s\nslurm_restart=%ld\nlease_s=%.3f\nbeat=%llu\n"
                           "beat_time=%s\ntoken=%016llx\n",
                     h->host, h->boot, h->pid, h->pid_start, h->start, h->slurm_job,
                     h->slurm_restart, h->lease_s, h->beat, beat_time, h->token);
    if (n < 0 || n > LOCK_BYTES - 40) n = LOCK_BYTES - 40;
    n += snprintf(buf + n, LOCK_BYTES - (size_t)n, "check=%016llx\n",
                  (unsigned long long)XXH3_64bits(buf, (size_t)n));
    memset(buf + n, ' ', LOCK_BYTES - 1 - (size_t)n); /* a fixed size: rewritten in place */
    buf[LOCK_BYTES - 1] = '\n';
}

static const char *field(const char *text, const char *key)
{
    size_t k = strlen(key);
    for (const char *l = text; l && *l; l = strchr(l, '\n'), l = l ? l + 1 : NULL)
        if (strncmp(l, key, k) == 0 && l[k] == '=') return l + k + 1;
    return NULL;
}

static void field_str(const char *text, const char *key, char *out, size_t n)
{
    const char *v = field(text, key);
    size_t len = v ? strcspn(v, "\n") : 0;
    if (len >= n) len = n - 1;
    memcpy(out, v ? v : "", len);
    out[len] = '\0';
    if (!out[0]) snprintf(out, n, "?");
}

static void decode(const char *text, holder *h)
{
    memset(h, 0, sizeof *h);
    const char *chk = strstr(text, "\ncheck=");
    if (strncmp(text, MAGIC "\n", strlen(MAGIC) + 1) != 0 || !chk) return;
    unsigned long long want = strtoull(chk + 7, NULL, 16);
    if (XXH3_64bits(text, (size_t)(chk + 1 - text)) != want) return;
    field_str(text, "host", h->host, sizeof h->host);
    field_str(text, "boot_id", h->boot, sizeof h->boot);
    field_str(text, "start", h->start, sizeof h->start);
    field_str(text, "slurm_job", h->slurm_job, sizeof h->slurm_job);
    const char *v;
    h->pid = (v = field(text, "pid")) ? strtol(v, NULL, 10) : 0;
    h->pid_start = (v = field(text, "pid_start")) ? strtoull(v, NULL, 10) : 0;
    h->slurm_restart = (v = field(text, "slurm_restart")) ? strtol(v, NULL, 10) : -1;
    h->lease_s = (v = field(text, "lease_s")) ? strtod(v, NULL) : 0;
    h->beat = (v = field(text, "beat")) ? strtoull(v, NULL, 10) : 0;
    h->token = (v = field(text, "token")) ? strtoull(v, NULL, 16) : 0;
    if (!(h->lease_s > 0)) h->lease_s = ISW_LOCK_LEASE_DEFAULT_S;
    h->valid = 1;
}

/* Read the lock at path: 0 (h filled; h->valid 0 when unreadable as a lock after a few tries,
 * for a heartbeat rewritten while reading), or an errno (ENOENT: no lock). */
static int read_lock(const char *path, holder *h, ino_t *ino, struct timespec *mtime)
{
    for (int attempt = 0; attempt < 5; attempt++) {
        int fd = open(path, O_RDONLY | O_CLOEXEC);
        if (fd < 0) return errno;
        struct stat sb;
        char buf[LOCK_BYTES + 1];
        ssize_t got = fstat(fd, &sb) == 0 ? pread(fd, buf, LOCK_BYTES, 0) : -1;
        int e = errno;
        close(fd);
        if (got < 0) return e;
        buf[got] = '\0';
        if (ino) *ino = sb.st_ino;
        if (mtime) *mtime = sb.st_mtim;
        decode(buf, h);
        if (h->valid) return 0;
        struct timespec ts = {0, 20000000L};
        nanosleep(&ts, NULL);
    }
    return 0;
}

static double ts_s(struct timespec t)
{
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The file system's "now": the mtime of a probe file written next to the lock. */
static int fs_now(const isw_lock *lk, double *now)
{
    int fd = open(lk->probe, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return -1;
    struct stat sb;
    int rc = write(fd, "p", 1) == 1 && fsync(fd) == 0 && fstat(fd, &sb) == 0 ? 0 : -1;
    close(fd);
    unlink(lk->probe);
    if (rc == 0) *now = ts_s(sb.st_mtim);
    return rc;
}

/* 1: someone holds a flock on path; 0: nobody; -1: cannot tell. */
static int flock_held(const char *path)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return -1;
    int r;
    if (flock(fd, LOCK_SH | LOCK_NB) == 0) {
        flock(fd, LOCK_UN);
        r = 0;
    } else {
        r = errno == EWOULDBLOCK ? 1 : -1;
    }
    close(fd);
    return r;
}

static int pid_alive(long pid, unsigned long long start)
{
    if (pid <= 0) return 0;
    if (kill((pid_t)pid, 0) != 0 && errno == ESRCH) return 0;
    /* A killed process not yet reaped (its parent, mpiexec say, died too) still answers
     * kill(pid, 0), but it has ended and dropped its files: it holds nothing. */
    char state = proc_state(pid);
    if (state == 'Z' || state == 'X') return 0;
    unsigned long long now = proc_start(pid);
    return !(start && now && now != start); /* a reused pid is not the holder */
}

/* Is holder h (its file's mtime) alive? Sets *may_run (it may still run: fence) and why. */
static int judge(const isw_lock *lk, const holder *h, double age_s, int *may_run, char *why,
                 size_t n)
{
    const holder *me = &lk->me;
    *may_run = 0;
    if (!h->valid) {
        /* Not readable as a lock (foreign or damaged): only its age can tell. */
        *may_run = 1;
        snprintf(why, n, "an unreadable lock file, untouched for %.0f s", age_s);
        return age_s <= ISW_LOCK_LEASE_DEFAULT_S;
    }
    if (me->slurm_restart >= 0 && strcmp(h->slurm_job, me->slurm_job) == 0 &&
        h->slurm_restart >= 0 && h->slurm_restart < me->slurm_restart) {
        *may_run = 1;
        snprintf(why, n,
                 "an earlier run (restart %ld) of this Slurm job %s, which Slurm has "
                 "restarted",
                 h->slurm_restart, h->slurm_job);
        return 0;
    }
    if (strcmp(h->host, me->host) == 0) {
        if (strcmp(h->boot, me->boot) != 0) {
            snprintf(why, n, "a run from before this host restarted");
            return 0;
        }
        int fl = flock_held(lk->path);
        if (fl == 1 || pid_alive(h->pid, h->pid_start)) return 1;
        snprintf(why, n, "a run whose process is gone");
        return 0;
    }
    *may_run = 1;
    if (age_s > h->lease_s) {
        snprintf(why, n, "a run on another host whose lease (%.0f s) expired %.0f s ago",
                 h->lease_s, age_s - h->lease_s);
        return 0;
    }
    return 1;
}

static void holder_text(const holder *h, double age_s, char *buf, size_t n)
{
    if (!h->valid) {
        snprintf(buf, n, "an unreadable lock, last changed %.0f s ago", age_s);
        return;
    }
    char slurm[96] = "";
    if (h->slurm_restart >= 0)
        snprintf(slurm, sizeof slurm, ", Slurm job %s restart %ld", h->slurm_job, h->slurm_restart);
    snprintf(buf, n, "host %s, pid %ld, started %s%s; heartbeat %.0f s ago, lease %.0f s", h->host,
             h->pid, h->start, slurm, age_s, h->lease_s);
}

/* ---- fence: a new inode for a file a stale writer may still have open ---- */

static isw_status fence_file(const char *path, isw_err *err)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.fence.tmp", path);
    int in = open(path, O_RDONLY | O_CLOEXEC);
    if (in < 0)
        return errno == ENOENT ? ISW_OK
                               : isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
    int out = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out < 0) {
        isw_status st = isw_err_set(err, ISW_ERR_IO, "%s: %s", tmp, strerror(errno));
        close(in);
        return st;
    }
    char buf[1 << 16];
    int bad = 0;
    for (;;) {
        ssize_t r = read(in, buf, sizeof buf);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) {
            bad = r < 0;
            break;
        }
        for (ssize_t off = 0; off < r && !bad;) {
            ssize_t w = write(out, buf + off, (size_t)(r - off));
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0)
                bad = 1;
            else
                off += w;
        }
        if (bad) break;
    }
    if (!bad && fsync(out) != 0) bad = 1;
    int e = errno;
    close(in);
    close(out);
    if (bad || rename(tmp, path) != 0) {
        if (!bad) e = errno;
        unlink(tmp);
        return isw_err_set(err, ISW_ERR_IO, "%s: moving it away from a stale writer: %s", path,
                           strerror(e));
    }
    char d[4096];
    snprintf(d, sizeof d, "%s", path);
    int dfd = open(dirname(d), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        fsync(dfd);
        close(dfd);
    }
    return ISW_OK;
}

/* ---- holding ---- */

static void set_lost(isw_lock *lk, const char *why)
{
    if (lk->lost) return;
    lk->lost = 1;
    lk->lost_at = isw_now_s();
    snprintf(lk->why, sizeof lk->why, "%s", why);
    if (lk->stop) *lk->stop = 1;
}

/* Does the path still hold our lock? Called with mu held. */
static void verify(isw_lock *lk)
{
    holder h;
    ino_t ino = 0;
    int e = read_lock(lk->path, &h, &ino, NULL);
    char why[400];
    if (e == ENOENT) {
        snprintf(why, sizeof why, "%.200s was removed", lk->path);
        set_lost(lk, why);
    } else if (e == 0 && (ino != lk->ino || !h.valid || h.token != lk->me.token)) {
        char who[300];
        holder_text(&h, 0, who, sizeof who);
        snprintf(why, sizeof why, "the lock %.100s was taken over (%.260s)", lk->path, who);
        set_lost(lk, why);
    }
}

static void heartbeat(isw_lock *lk)
{
    double t0 = isw_now_s();
    verify(lk);
    if (lk->lost) return;
    char text[LOCK_BYTES];
    lk->me.beat++;
    encode(&lk->me, text);
    if (pwrite(lk->fd, text, LOCK_BYTES, 0) == LOCK_BYTES && fdatasync(lk->fd) == 0) {
        lk->valid_until = t0 + 0.75 * lk->lease_s;
    } else if (isw_now_s() > lk->valid_until) {
        char why[400];
        snprintf(why, sizeof why, "%.200s: the heartbeat failed (%s) until the lease ran out",
                 lk->path, strerror(errno));
        set_lost(lk, why);
    }
}

static void *beat_main(void *arg)
{
    isw_lock *lk = arg;
    pthread_mutex_lock(&lk->mu);
    while (!lk->quit) {
        double period = lk->lost ? 0.5 : 0.25 * lk->lease_s;
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        double t = (double)ts.tv_nsec * 1e-9 + period;
        ts.tv_sec += (time_t)t;
        ts.tv_nsec = (long)((t - (double)(time_t)t) * 1e9);
        pthread_cond_timedwait(&lk->cv, &lk->mu, &ts);
        if (lk->quit) break;
        if (!lk->lost) heartbeat(lk);
        if (lk->lost && lk->fail_stop_s > 0 && isw_now_s() - lk->lost_at > lk->fail_stop_s) {
            fprintf(stderr,
                    "isosweep: lost the output: %s; this run writes nothing more (it stopped "
                    "%.0f s ago) and ends now, exit 1\n",
                    lk->why, lk->fail_stop_s);
            fflush(stderr);
            _exit(1);
        }
    }
    pthread_mutex_unlock(&lk->mu);
    return NULL;
}

static void lock_free(isw_lock *lk)
{
    if (!lk) return;
    if (lk->fd >= 0) close(lk->fd);
    pthread_mutex_destroy(&lk->mu);
    pthread_cond_destroy(&lk->cv);
    isw_free(lk);
}

/* ---- taking it ---- */

static double env_lease(void)
{
    const char *e = getenv("ISW_LOCK_LEASE_S");
    double v = e && *e ? strtod(e, NULL) : 0;
    return v > 0 ? v : ISW_LOCK_LEASE_DEFAULT_S;
}

/* Our lock, complete, under a private name (and flock'd) before anyone can see it. */
static isw_status write_own(isw_lock *lk, const char *tmp, isw_err *err)
{
    char text[LOCK_BYTES];
    encode(&lk->me, text);
    lk->fd = open(tmp, O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (lk->fd < 0 || pwrite(lk->fd, text, LOCK_BYTES, 0) != LOCK_BYTES || fdatasync(lk->fd) != 0) {
        isw_status st = isw_err_set(err, ISW_ERR_IO, "%s: %s", tmp, strerror(errno));
        unlink(tmp);
        return st;
    }
    (void)flock(lk->fd, LOCK_EX | LOCK_NB); /* the same-host liveness sign; optional */
    struct stat sb;
    fstat(lk->fd, &sb);
    lk->ino = sb.st_ino;
    return ISW_OK;
}

/* Replace the dead holder h (file inode ino) by our lock tmp, under the takeover mutex.
 * 1: done; 0: try again (another taker, or the lock changed); -1: *st says why. */
static int take_over(isw_lock *lk, const char *tmp, const char *mutex, const holder *h, ino_t ino,
                     double now, double t_end, isw_status *st, isw_err *err)
{
    if (link(tmp, mutex) != 0) {
        struct stat ms;
        if (errno == EEXIST && stat(mutex, &ms) == 0 && now - ts_s(ms.st_mtim) > 10.0) {
            unlink(mutex); /* a taker that died in the middle */
        } else if (isw_now_s() > t_end) {
            *st = isw_err_set(err, ISW_ERR_LOCKED, "another run is taking over the lock %s",
                              lk->path);
            return -1;
        } else {
            struct timespec ts = {0, 100000000L};
            nanosleep(&ts, NULL);
        }
        return 0;
    }
    holder again;
    ino_t ino2;
    if (read_lock(lk->path, &again, &ino2, NULL) != 0 || ino2 != ino || again.token != h->token ||
        again.beat != h->beat) {
        unlink(mutex); /* it changed under us: judge again */
        return 0;
    }
    if (rename(tmp, lk->path) != 0) {
        *st = isw_err_set(err, ISW_ERR_IO, "%s: %s", lk->path, strerror(errno));
        unlink(mutex);
        return -1;
    }
    unlink(mutex);
    return 1;
}

/* A new lock for out with its paths: tmp (our lock before it is in place) and mutex (the
 * takeover's), each 4200 bytes. NULL with err set on failure. */
static isw_lock *lock_new(const char *out, const isw_lock_opts *o, char *tmp, char *mutex,
                          isw_err *err)
{
    isw_lock *lk = isw_calloc(1, sizeof *lk);
    if (!lk) {
        isw_err_set(err, ISW_ERR_NOMEM, "lock: out of memory");
        return NULL;
    }
    lk->fd = -1;
    pthread_mutex_init(&lk->mu, NULL);
    pthread_cond_init(&lk->cv, NULL);
    lk->lease_s = o && o->lease_s > 0 ? o->lease_s : env_lease();
    lk->stop = o ? o->stop : NULL;
    lk->fail_stop_s = o ? o->fail_stop_s : 0;
    self_holder(&lk->me, lk->lease_s);
    if ((size_t)snprintf(lk->path, sizeof lk->path, "%s.lock", out) >= sizeof lk->path - 300 ||
        (size_t)snprintf(lk->probe, sizeof lk->probe, "%s.probe.%s.%ld", lk->path, lk->me.host,
                         lk->me.pid) >= sizeof lk->probe ||
        (size_t)snprintf(tmp, 4200, "%s.%s.%ld.tmp", lk->path, lk->me.host, lk->me.pid) >= 4200 ||
        (size_t)snprintf(mutex, 4200, "%s.takeover", lk->path) >= 4200) {
        lock_free(lk);
        isw_err_set(err, ISW_ERR_RANGE, "%s: path too long", out);
        return NULL;
    }
    return lk;
}

isw_status isw_lock_acquire(const char *out, const isw_lock_opts *o, isw_lock **lkp, char *note,
                            size_t n, isw_err *err)
{
    *lkp = NULL;
    if (note && n) note[0] = '\0';
    char tmp[4200], mutex[4200];
    isw_lock *lk = lock_new(out, o, tmp, mutex, err);
    if (!lk) return err ? err->code : ISW_ERR_NOMEM;
    if (write_own(lk, tmp, err) != ISW_OK) {
        lock_free(lk);
        return err ? err->code : ISW_ERR_IO;
    }
    isw_status st = ISW_OK;
    int owned = 0, fence = 0;
    double t_end = isw_now_s() + 15.0; /* bound on waiting out another taker */
    while (!owned && st == ISW_OK) {
        if (link(tmp, lk->path) == 0) {
            unlink(tmp);
            owned = 1;
            break;
        }
        if (errno != EEXIST) {
            st = isw_err_set(err, ISW_ERR_IO, "%s: %s", lk->path, strerror(errno));
            break;
        }
        holder h;
        ino_t ino;
        struct timespec mt;
        int e = read_lock(lk->path, &h, &ino, &mt);
        if (e == ENOENT) continue; /* released meanwhile: try again */
        double now;
        if (e != 0 || fs_now(lk, &now) != 0) {
            st = isw_err_set(err, ISW_ERR_IO, "%s: %s", e ? lk->path : lk->probe,
                             strerror(e ? e : errno));
            break;
        }
        double age = now - ts_s(mt);
        int may_run;
        char why[300], who[300];
        holder_text(&h, age, who, sizeof who);
        if (judge(lk, &h, age, &may_run, why, sizeof why)) {
            st = isw_err_set(err, ISW_ERR_LOCKED,
                             "%s is being written by another run (%s): one writer per output; "
                             "wait for it to end or use another -o (lock %s)",
                             out, who, lk->path);
            break;
        }
        /* Dead: take it over, one taker at a time. */
        int r = take_over(lk, tmp, mutex, &h, ino, now, t_end, &st, err);
        if (r <= 0) continue;
        owned = 1;
        fence = may_run;
        if (note && n) snprintf(note, n, "took over the lock %s from %s (%s)", lk->path, why, who);
    }
    if (!owned) {
        unlink(tmp);
        lock_free(lk);
        return st;
    }
    lk->valid_until = isw_now_s() + 0.75 * lk->lease_s;
    for (size_t i = 0; fence && o && o->fence && o->fence[i] && st == ISW_OK; i++)
        st = fence_file(o->fence[i], err);
    if (st == ISW_OK && pthread_create(&lk->th, NULL, beat_main, lk) != 0)
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot start the heartbeat thread", lk->path);
    else if (st == ISW_OK)
        lk->th_started = 1;
    if (st != ISW_OK) {
        isw_lock_release(lk);
        return st;
    }
    *lkp = lk;
    return ISW_OK;
}

isw_status isw_lock_check(isw_lock *lk, isw_err *err)
{
    if (!lk) return ISW_OK;
    pthread_mutex_lock(&lk->mu);
    if (!lk->lost) verify(lk);
    if (!lk->lost && isw_now_s() > lk->valid_until) {
        char why[400];
        snprintf(why, sizeof why, "%.200s: no heartbeat within the lease (%.0f s)", lk->path,
                 lk->lease_s);
        set_lost(lk, why);
    }
    isw_status st = ISW_OK;
    if (lk->lost)
        st = isw_err_set(err, ISW_ERR_LOCKED, "lost the output: %s; this run writes nothing more",
                         lk->why);
    pthread_mutex_unlock(&lk->mu);
    return st;
}

void isw_lock_release(isw_lock *lk)
{
    if (!lk) return;
    if (lk->th_started) {
        pthread_mutex_lock(&lk->mu);
        lk->quit = 1;
        pthread_cond_signal(&lk->cv);
        pthread_mutex_unlock(&lk->mu);
        pthread_join(lk->th, NULL);
    }
    pthread_mutex_lock(&lk->mu);
    if (!lk->lost) verify(lk);
    if (!lk->lost) unlink(lk->path);
    pthread_mutex_unlock(&lk->mu);
    lock_free(lk);
}

const char *isw_lock_path(const isw_lock *lk)
{
    return lk->path;
}
