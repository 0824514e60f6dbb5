// Preloaded into every process of `scripts/sanitize.sh tsan`: pthread_mutex_clocklock() as
// pthread_mutex_timedlock(). Debian's Fast DDS locks its timed mutexes with
// pthread_mutex_clocklock (libstdc++'s std::timed_mutex::try_lock_until on a steady clock), which
// gcc 12's ThreadSanitizer does not intercept. It saw every unlock but not the lock, and reported
// "unlock of an unlocked mutex" in StatelessWriter::send_nts for each participant made. Handing
// the lock to timedlock, which it intercepts, lets it see the pair (and the happens-before edge
// the mutex gives) instead of suppressing the report.
#include <pthread.h>
#include <time.h>

extern "C" int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock,
                                       const struct timespec* deadline) {
  if (clock == CLOCK_REALTIME) return pthread_mutex_timedlock(mutex, deadline);
  // The same deadline on the real-time clock: now + (deadline - now on `clock`).
  timespec now_on_clock{};
  timespec now_real{};
  clock_gettime(clock, &now_on_clock);
  clock_gettime(CLOCK_REALTIME, &now_real);
  long long left_ns =
      (static_cast<long long>(deadline->tv_sec) - now_on_clock.tv_sec) * 1000000000LL +
      (deadline->tv_nsec - now_on_clock.tv_nsec);
  if (left_ns < 0) left_ns = 0;
  const long long real_ns =
      static_cast<long long>(now_real.tv_sec) * 1000000000LL + now_real.tv_nsec + left_ns;
  const timespec real_deadline{static_cast<time_t>(real_ns / 1000000000LL),
                               static_cast<long>(real_ns % 1000000000LL)};
  return pthread_mutex_timedlock(mutex, &real_deadline);
}
