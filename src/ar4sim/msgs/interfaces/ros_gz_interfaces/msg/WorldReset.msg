bool all
bool time_only
bool model_only
