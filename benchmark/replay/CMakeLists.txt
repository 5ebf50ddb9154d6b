# Replay throughput benchmark (io component).
