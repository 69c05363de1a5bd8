// PLACEHOLDER until the first problems file lands.
