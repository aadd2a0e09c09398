# The world step's rigid-body bookkeeping (engine/world.c) against closed forms.
fx_test(test_world SOURCES test_world.c LABEL unit)
fx_scale_timeouts()
