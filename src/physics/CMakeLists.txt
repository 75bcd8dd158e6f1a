# physics: Bullet collision world over the same soup — sphere sweeps, UAV bodies, contacts.
drnsim_add_module(physics
  SOURCES collision_world.cc flight.cc
  DEPS drnsim::scene Bullet::Bullet)
