add_subdirectory(replay)  # replay throughput (owned by the io component)
