# Node parameters of the rostests (loaded over config/arbiter.yaml): a non-zero fallback speed so that
# "exactly the fallback" is a real check, no hold and a fast rise so recoveries take a tick, and a
# generous simulation budget so decisions do not depend on the machine's load.
fallback_speed: 0.5
hold_time: 0.0
rise_rate: 100.0
time_budget: 5.0
