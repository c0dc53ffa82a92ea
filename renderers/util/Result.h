// Result<T>: the value of an operation that can fail with a message for the user.
// Loaders and compilers return this instead of throwing, so callers (the CLI, the
// window) decide whether a failure is fatal (exit 2) or shown and survived.
#pragma once
#include <optional>
#include <string>
#include <utility>

namespace tl {

struct Error {
    std::string message;
};

template <class T>
class Result {
public:
    Result(T value) : mValue(std::move(value)) {}
    Result(Error e) : mError(std::move(e.message)) {}
    explicit operator bool() const { return mValue.has_value(); }
    bool ok() const { return mValue.has_value(); }
    T& value() { return *mValue; }
    const T& value() const { return *mValue; }
    T* operator->() { return &*mValue; }
    const T* operator->() const { return &*mValue; }
    T& operator*() { return *mValue; }
    const std::string& error() const { return mError; }

private:
    std::optional<T> mValue;
    std::string mError;
};

inline Error makeError(std::string msg) { return Error{std::move(msg)}; }

}  // namespace tl
