// The one way Sortie includes Boost.Asio. Boost 1.74's Asio fails to compile under
// C++20/23 with g++ 12 (awaitable.hpp uses std::exchange without including <utility>);
// including <utility> first fixes it once, here, for every user.
#pragma once

#include <utility>

#include <boost/asio.hpp>
