// A mutex and scoped lock annotated for Clang's thread-safety analysis (-Wthread-safety),
// so members marked SORTIE_GUARDED_BY are checked at compile time; with GCC the
// annotations compile away. Private to db/ (the recorder); any thread may use them.
#pragma once

#include <mutex>

#if defined(__clang__)
#define SORTIE_THREAD_ANNOTATION(x) __attribute__((x))
#else
#define SORTIE_THREAD_ANNOTATION(x)
#endif

#define SORTIE_CAPABILITY(x) SORTIE_THREAD_ANNOTATION(capability(x))
#define SORTIE_SCOPED_CAPABILITY SORTIE_THREAD_ANNOTATION(scoped_lockable)
#define SORTIE_GUARDED_BY(x) SORTIE_THREAD_ANNOTATION(guarded_by(x))
#define SORTIE_REQUIRES(...) SORTIE_THREAD_ANNOTATION(requires_capability(__VA_ARGS__))
#define SORTIE_EXCLUDES(...) SORTIE_THREAD_ANNOTATION(locks_excluded(__VA_ARGS__))
#define SORTIE_ACQUIRE(...) SORTIE_THREAD_ANNOTATION(acquire_capability(__VA_ARGS__))
#define SORTIE_RELEASE(...) SORTIE_THREAD_ANNOTATION(release_capability(__VA_ARGS__))

namespace sortie::db::detail {

// std::mutex with annotations. It is BasicLockable, so std::condition_variable_any can
// wait on it directly while a MutexLock holds it.
class SORTIE_CAPABILITY("mutex") Mutex {
 public:
  void lock() SORTIE_ACQUIRE() { mutex_.lock(); }
  void unlock() SORTIE_RELEASE() { mutex_.unlock(); }

 private:
  std::mutex mutex_;
};

// Holds a Mutex for the enclosing scope.
class SORTIE_SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex& mutex) SORTIE_ACQUIRE(mutex) : mutex_(mutex) { mutex_.lock(); }
  ~MutexLock() SORTIE_RELEASE() { mutex_.unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

 private:
  Mutex& mutex_;
};

}  // namespace sortie::db::detail
