# The viewer's pure part: the births feed, with no GL context (label unit). The GL tests are
# tests/render (label render), run under Xvfb.
wake_unit_test(render_feed_test SOURCES births_feed_test.cpp LIBS wake::render_feed)
