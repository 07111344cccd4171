// A value or the reason there is none: the expected-style return of every decoder and of every
// setup step (configuration, URIs, opening what the configuration names).
//
// GCC 12 in C++20 mode has no std::expected, so this is the small subset of it the tree needs:
// has_value/value/error, `*`, `->`, value_or, and implicit construction from either a value or
// an E (`return Error::bad_checksum;`, `return SetupError{"missing host"};`). Pure: the standard
// library alone, so the codec and the render client's library can include it.
#pragma once

#include <cassert>
#include <concepts>
#include <optional>
#include <type_traits>
#include <utility>
#include <variant>

namespace wake::common {

template <class T, class E>
class [[nodiscard]] Result {
public:
    // Not explicit on purpose: `return value;` and `return Error::x;` both read naturally.
    template <class U = T>
    requires(std::constructible_from<T, U&&> && !std::same_as<std::remove_cvref_t<U>, E> &&
             !std::same_as<std::remove_cvref_t<U>, Result>) Result(U&& value)
        : v_(std::in_place_index<0>, std::forward<U>(value)) {}
    Result(E error) noexcept(std::is_nothrow_move_constructible_v<E>)
        : v_(std::in_place_index<1>, std::move(error)) {}

    [[nodiscard]] bool has_value() const noexcept { return v_.index() == 0; }
    explicit operator bool() const noexcept { return has_value(); }

    [[nodiscard]] T& value() & noexcept {
        assert(has_value());
        return *std::get_if<0>(&v_);
    }
    [[nodiscard]] const T& value() const& noexcept {
        assert(has_value());
        return *std::get_if<0>(&v_);
    }
    [[nodiscard]] T&& value() && noexcept {
        assert(has_value());
        return std::move(*std::get_if<0>(&v_));
    }
    // A reference, so that an error carrying a message is not copied to be looked at; an rvalue
    // Result hands its error on (`return std::move(r).error();`).
    [[nodiscard]] const E& error() const& noexcept {
        assert(!has_value());
        return *std::get_if<1>(&v_);
    }
    [[nodiscard]] E&& error() && noexcept {
        assert(!has_value());
        return std::move(*std::get_if<1>(&v_));
    }
    /// The value, or `fallback` when there is none.
    template <class U>
    [[nodiscard]] T value_or(U&& fallback) const& {
        return has_value() ? value() : static_cast<T>(std::forward<U>(fallback));
    }
    template <class U>
    [[nodiscard]] T value_or(U&& fallback) && {
        return has_value() ? std::move(*this).value() : static_cast<T>(std::forward<U>(fallback));
    }

    T& operator*() & noexcept { return value(); }
    const T& operator*() const& noexcept { return value(); }
    T&& operator*() && noexcept { return std::move(*this).value(); }
    T* operator->() noexcept { return &value(); }
    const T* operator->() const noexcept { return &value(); }

private:
    std::variant<T, E> v_;
};

/// Success with nothing to return, or the reason for failure.
template <class E>
class [[nodiscard]] Result<void, E> {
public:
    Result() noexcept = default;
    Result(E error) noexcept(std::is_nothrow_move_constructible_v<E>) : error_(std::move(error)) {}

    [[nodiscard]] bool has_value() const noexcept { return !error_.has_value(); }
    explicit operator bool() const noexcept { return has_value(); }
    [[nodiscard]] const E& error() const& noexcept {
        assert(!has_value());
        return *error_;
    }
    [[nodiscard]] E&& error() && noexcept {
        assert(!has_value());
        return std::move(*error_);
    }

private:
    std::optional<E> error_;
};

}  // namespace wake::common
