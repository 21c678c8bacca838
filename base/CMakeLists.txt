# The conventions every component shares: Result<T> at API boundaries, CHECK for internal invariants, and the one
# home of the product's defaults and limits; the one HTML escaping of every page; the wall clock as text.
radiance_component(NAME base FOLDER base HEADER_ONLY PUBLIC_HEADERS result.h check.h limits.h text.h clock.h)
