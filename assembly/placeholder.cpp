// PLACEHOLDER until the first assembly file lands.
