//! Datasets: samples × reachable goals with the nine features.
